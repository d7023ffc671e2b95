// Recognising and describing every capture format: those known by their first bytes
// (formats/header_probe.cpp) and video, through libav.
#include "formats/probe.hpp"

#include <string>

#include "formats/ltc.hpp"
#include "formats/video.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

ProbeReport probe_video(const std::string& path, VideoInfo video) {
  ProbeReport report;
  report.path = path;
  report.format = "video (" + video.container + ")";
  if (video.video) {
    ProbeStream s;
    s.kind = "video";
    s.rate_hz = video.video->frame_rate.to_double();
    s.frames = video.video->frames;
    s.duration_s = video.video->duration_s;
    s.channels = 1;
    s.detail = video.video->codec + " " + std::to_string(video.video->width) + "×" +
               std::to_string(video.video->height) + ", " + video.video->frame_rate.to_string() +
               " fps";
    report.streams.push_back(s);
  }
  if (video.audio) {
    ProbeStream a;
    a.kind = "audio";
    a.rate_hz = video.audio->sample_rate;
    a.duration_s = video.audio->duration_s;
    a.frames =
        static_cast<std::int64_t>(std::llround(video.audio->duration_s * video.audio->sample_rate));
    a.channels = static_cast<std::size_t>(video.audio->channels);
    a.detail = video.audio->codec + " (the camera's own sound, for sync)";
    report.streams.push_back(a);
  }
  if (std::optional<Timecode> start = video.start_timecode()) {
    report.start_timecode = start->to_string() + " at " + start->rate.name();
    report.timecode_source = video.timecode_origin;
  } else {
    report.timecode_source = video.timecode_problem();
  }
  if (video.container == "dv") {
    DvTimecodes packs = read_dv_timecodes(path);
    if (!packs.frames.empty()) {
      report.notes.push_back("DV timecode packs in " + std::to_string(packs.frames.size()) +
                             " frames, " + packs.frames.front().to_string() + " to " +
                             packs.frames.back().to_string());
      for (std::size_t i = 1; i < packs.frames.size(); ++i) {
        if (!(packs.frames[i] == add_frames(packs.frames[i - 1], 1))) {
          report.warnings.push_back("DV timecode jumps from " + packs.frames[i - 1].to_string() +
                                    " to " + packs.frames[i].to_string() + " at frame " +
                                    std::to_string(i));
          break;
        }
      }
    }
    if (packs.missing > 0)
      report.warnings.push_back(std::to_string(packs.missing) +
                                " DV frames carry no readable timecode pack");
  }
  report.warnings.insert(report.warnings.end(), video.warnings.begin(), video.warnings.end());
  return report;
}

// Everything FFmpeg reads that has a video stream is camcorder video; nullopt for anything else.
std::optional<VideoInfo> camcorder_video(const std::string& path) {
  try {
    VideoInfo info = read_video_info(path);
    if (info.video) return info;
  } catch (const Error& e) {
    if (e.code() == Errc::not_found) throw;
  }
  return std::nullopt;
}

}  // namespace

std::optional<StreamKind> recognise_stream(const std::string& path) {
  if (std::optional<StreamKind> known = recognise_by_header(path)) return known;
  if (camcorder_video(path)) return StreamKind::video;
  return std::nullopt;
}

ProbeReport probe_file(const std::string& path) {
  if (recognise_by_header(path)) return probe_by_header(path);
  if (std::optional<VideoInfo> video = camcorder_video(path)) return probe_video(path, *video);
  throw Error(Errc::unsupported, "not a format swh reads", ErrorPosition::of(path), kFormatsRead);
}

}  // namespace swh::formats
