// Videos that swh-captured recorded carry a per-frame sidecar (NAME.frames.csv beside NAME.mkv):
// ingest fits the camera's clock over all of the take's frames (capture/camera_clock.hpp) and
// places the video by it — its first frame's time of day, to well under a frame, as the
// stream's most exact recorded start ("camera clock"), with a confidence from the clock's jitter
// and source — and notes what the recording lost.
//
//   CameraTiming timing = camera_timing(read_file("cam1.frames.csv"), "cam1.frames.csv", rate);
//   apply_camera_timing(video_stream, timing, sidecar_sha256);
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/frame_rate.hpp"
#include "formats/take_stream.hpp"

namespace swh::ingest {

// The sidecar beside a delivered video: NAME.frames.csv for NAME.mkv (or any extension).
std::string sidecar_path_for(const std::string& video_path);
bool is_sidecar_name(std::string_view file_name);

struct CameraTiming {
  formats::RecordedStart start;       // of the first frame, by the fitted clock
  std::vector<std::string> warnings;  // frames lost or incomplete, a cut last line
  std::string details;                // JSON: frames, lost, incomplete, jitter, drift, clock
};

// Throws swh::Error (parse_error) for a sidecar that cannot be read, or one without frames.
CameraTiming camera_timing(std::string_view sidecar_text, const std::string& source,
                           const FrameRate& session_rate);

// The timing's start first in the video's starts, its warnings and its details (with the
// sidecar's stored SHA-256, so that a later ingest of the take finds it again) added.
void apply_camera_timing(formats::TakeStream& video, const CameraTiming& timing,
                         const std::string& sidecar_sha256);
// The stored sidecar's SHA-256 a video's details name; empty when none.
std::string sidecar_sha256_of(const std::string& details);

}  // namespace swh::ingest
