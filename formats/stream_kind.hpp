// The kinds of capture media a take's stream holds, and their names as the catalog stores them.
#pragma once

namespace swh::formats {

enum class StreamKind { audio, video, markers, motion };

const char* stream_kind_name(StreamKind kind);  // "audio", "video", "markers", "motion"

}  // namespace swh::formats
