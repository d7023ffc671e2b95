// What a capture file holds, for people and scripts (`swh probe`): its format, its streams with
// rates, durations and channel names, its start timecode and where that came from, and
// anything suspicious. The format is recognised from the file's bytes, not its name.
//
// This part knows the formats by their first bytes (C3D, BVH, audio) and links only the small
// codec libraries, so that probing a C3D loads no video codec; formats/probe.hpp adds video.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/stream_kind.hpp"

namespace swh::formats {

struct ProbeStream {
  std::string kind;         // "markers", "analog", "skeleton", "audio"
  double rate_hz = 0;       // frames or samples per second
  std::int64_t frames = 0;  // frames or samples
  double duration_s = 0;
  std::size_t channels = 0;        // markers, analog channels, joints, audio channels
  std::vector<std::string> names;  // their labels, where the file has them
  std::string detail;              // e.g. "int16, scale 0.0833 mm"
};

struct ProbeReport {
  std::string path;
  std::string format;  // "C3D (Intel, int16)", "BVH"
  std::vector<ProbeStream> streams;
  std::optional<std::string> start_timecode;  // "22:40:10:00 at 25"
  std::string timecode_source;                // where it came from, or why there is none
  std::vector<std::string> notes;             // facts worth knowing (events, first frame)
  std::vector<std::string> warnings;          // anything suspicious
};

// The kind of a C3D (markers), BVH (motion) or audio file, from its first bytes; nullopt for
// anything else, video among it. Throws swh::Error (not_found, io_error).
std::optional<StreamKind> recognise_by_header(const std::string& path);
// A C3D, BVH or audio file described. Throws swh::Error: not_found, io_error, format_error
// (damaged), unsupported (not one of these).
ProbeReport probe_by_header(const std::string& path);

// Whether the name ends as capture media usually does (.wav, .mov, .c3d, ...): such a file
// that is not recognised is damaged, not something else.
bool has_media_extension(const std::string& path);
// The formats swh reads, for error messages.
extern const char* const kFormatsRead;

}  // namespace swh::formats
