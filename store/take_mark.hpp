// An operator's verdict on a take, kept as history in the catalog; the latest applies.
#pragma once

#include "swh/enum_names.hpp"

namespace swh::store {

enum class TakeMark { good, bad, unmarked };

inline constexpr EnumNames<TakeMark, 3> kTakeMarkNames{"take mark", {"good", "bad", "unmarked"}};

// As JSON (nlohmann::json, found by ADL), a kind is its name, never its number.
template <typename Json>
void to_json(Json& json, TakeMark value) {
  json = kTakeMarkNames[value];
}

}  // namespace swh::store
