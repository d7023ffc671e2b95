#include "ingest/camera_timing.hpp"

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "capture/camera_clock.hpp"
#include "capture/frame_sidecar.hpp"
#include "core/json_text.hpp"
#include "swh/error.hpp"

namespace swh::ingest {

namespace {
constexpr std::string_view kSidecarSuffix = ".frames.csv";
}

std::string sidecar_path_for(const std::string& video_path) {
  return std::filesystem::path(video_path).replace_extension().string() +
         std::string(kSidecarSuffix);
}

bool is_sidecar_name(std::string_view file_name) {
  return file_name.ends_with(kSidecarSuffix);
}

CameraTiming camera_timing(std::string_view sidecar_text, const std::string& source,
                           const FrameRate& session_rate) {
  const capture::SidecarRead read = capture::parse_sidecar(sidecar_text, source);
  const capture::FrameSidecar& s = read.sidecar;
  if (s.frames.empty()) {
    throw Error(Errc::parse_error, "the frames file lists no frames", ErrorPosition::of(source),
                "the camera recorded nothing: leave the file out");
  }
  const capture::CameraClockFit fit = s.fit_clock(source);
  const capture::FrameRecord& first = s.frames.front();
  const std::int64_t first_ns = fit.real_time_ns({first.frame_id, first.device_ns, first.host_ns});
  CameraTiming timing;
  timing.start.time_of_day_s = capture::time_of_day_s(first_ns, s.utc_offset_s);
  timing.start.timecode =
      capture::timecode_at(timing.start.time_of_day_s, session_rate).to_string() + " at " +
      session_rate.name();
  char fitted[160];
  std::snprintf(fitted, sizeof fitted, "%zu frames, jitter %.2f ms, drift %.1f ppm", fit.samples,
                fit.jitter_s * 1e3, fit.drift_ppm());
  timing.start.source =
      std::string(capture::kClockSourceNames[s.clock]) + " of " + s.camera + " (" + fitted + ")";
  timing.start.confidence = capture::clock_confidence(fit, s.nominal_fps);
  std::uint64_t incomplete = 0;
  for (const capture::FrameRecord& f : s.frames) incomplete += f.incomplete ? 1 : 0;
  if (const std::uint64_t lost = s.frames_lost(); lost > 0)
    timing.warnings.push_back("the camera lost " + std::to_string(lost) + " frames");
  if (incomplete > 0)
    timing.warnings.push_back(std::to_string(incomplete) +
                              " frames came with packets missing (black where they were)");
  if (read.cut_short)
    timing.warnings.push_back("the recorder stopped mid-line: its last frame line is left out");
  timing.details = json_text({{"clock", capture::kClockSourceNames[s.clock]},
                              {"camera", s.camera},
                              {"frames", s.frames.size()},
                              {"frames_lost", s.frames_lost()},
                              {"frames_incomplete", incomplete},
                              {"jitter_s", fit.jitter_s},
                              {"drift_ppm", fit.drift_ppm()}});
  return timing;
}

void apply_camera_timing(formats::TakeStream& video, const CameraTiming& timing,
                         const std::string& sidecar_sha256) {
  video.starts.insert(video.starts.begin(), timing.start);
  video.warnings.insert(video.warnings.end(), timing.warnings.begin(), timing.warnings.end());
  nlohmann::json details = nlohmann::json::parse(video.details, nullptr, false);
  if (!details.is_object()) details = nlohmann::json::object();
  nlohmann::json camera = nlohmann::json::parse(timing.details);
  camera["frames_file_sha256"] = sidecar_sha256;
  details["camera_clock"] = camera;
  video.details = json_text(details);
}

std::string sidecar_sha256_of(const std::string& details) {
  const nlohmann::json j = nlohmann::json::parse(details, nullptr, false);
  if (!j.is_object() || !j.contains("camera_clock")) return "";
  const nlohmann::json& c = j["camera_clock"];
  return c.is_object() && c.contains("frames_file_sha256") && c["frames_file_sha256"].is_string()
             ? c["frames_file_sha256"].get<std::string>()
             : "";
}

}  // namespace swh::ingest
