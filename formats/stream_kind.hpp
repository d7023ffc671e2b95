// The kinds of capture media a take's stream holds, and their names as the catalog stores them.
#pragma once

#include <optional>
#include <string_view>

namespace swh::formats {

enum class StreamKind { audio, video, markers, motion };

const char* stream_kind_name(StreamKind kind);  // "audio", "video", "markers", "motion"
std::optional<StreamKind> stream_kind_named(std::string_view name);  // none for another word

}  // namespace swh::formats
