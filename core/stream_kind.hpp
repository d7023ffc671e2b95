// The kinds of capture media a take's stream holds, and their names as the catalog stores them.
#pragma once

#include "swh/enum_names.hpp"

namespace swh {

enum class StreamKind { audio, video, markers, motion };

inline constexpr EnumNames<StreamKind, 4> kStreamKindNames{"stream kind",
                                                           {"audio", "video", "markers", "motion"}};

// As JSON (nlohmann::json, found by ADL), a kind is its name, never its number.
template <typename Json>
void to_json(Json& json, StreamKind value) {
  json = kStreamKindNames[value];
}

}  // namespace swh
