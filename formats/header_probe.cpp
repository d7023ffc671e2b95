// Recognising and describing the capture formats known by their first bytes: C3D, BVH, audio.
#include "formats/header_probe.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/file.hpp"
#include "core/text.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/ltc.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

std::string first_bytes(const std::string& path, std::size_t count) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

std::string format_number(double value, int digits = 4) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

ProbeReport probe_c3d(const std::string& path) {
  C3dFile c3d = read_c3d(path);
  ProbeReport report;
  report.path = path;
  report.format = std::string("C3D (") + c3d_processor_name(c3d.processor) + ", " +
                  (c3d.storage == C3dStorage::real ? "float" : "int16") + ")";
  ProbeStream markers;
  markers.kind = "markers";
  markers.rate_hz = c3d.point_rate;
  markers.frames = c3d.frame_count;
  markers.duration_s =
      c3d.point_rate > 0 ? static_cast<double>(c3d.frame_count) / c3d.point_rate : 0;
  markers.channels = c3d.point_count();
  markers.names = c3d.point_labels;
  markers.detail =
      (c3d.storage == C3dStorage::real ? "float"
                                       : "int16 × " + format_number(std::fabs(c3d.point_scale))) +
      " " + (c3d.point_units.empty() ? "(no units)" : c3d.point_units);
  report.streams.push_back(markers);
  if (c3d.analog_channel_count() > 0) {
    ProbeStream analog;
    analog.kind = "analog";
    analog.rate_hz = c3d.analog_rate;
    analog.frames = static_cast<std::int64_t>(c3d.analog_sample_count());
    analog.duration_s = markers.duration_s;
    analog.channels = c3d.analog_channel_count();
    analog.names = c3d.analog_labels;
    analog.detail = std::to_string(c3d.analog_samples_per_frame) + " samples per frame" +
                    (c3d.analog_unsigned ? ", unsigned" : "");
    report.streams.push_back(analog);
  }
  report.timecode_source = "none: C3D records frame " + std::to_string(c3d.first_frame) +
                           " as its first; the session's timecode origin places it";
  report.notes.push_back(std::to_string(c3d.parameters.size()) + " parameters in " +
                         std::to_string(c3d.groups.size()) + " groups");
  if (!c3d.events.empty()) {
    std::string events;
    for (const C3dEvent& e : c3d.events)
      events += (events.empty() ? "" : ", ") + e.label +
                (e.context.empty() ? "" : " (" + e.context + ")") + " at " +
                format_number(e.time_s) + " s";
    report.notes.push_back(std::to_string(c3d.events.size()) + " events: " + events);
  }
  report.warnings = c3d.warnings;
  if (c3d.residuals_unrecorded) {
    report.notes.push_back(
        "every residual word is -1 (invalid, by the C3D guide) though the points move: the "
        "file records no residuals, and a point is read as valid wherever it is not at the "
        "origin");
  }
  // Occlusion: how much of the marker data is missing, and the worst marker.
  if (c3d.frame_count > 0 && c3d.point_count() > 0) {
    std::vector<std::size_t> missing(c3d.point_count(), 0);
    std::size_t total = 0;
    for (std::size_t i = 0; i < c3d.residuals.size(); ++i) {
      if (c3d.residuals[i] < 0) {
        ++missing[i % c3d.point_count()];
        ++total;
      }
    }
    double fraction = static_cast<double>(total) / static_cast<double>(c3d.residuals.size());
    if (fraction > 0) {
      std::size_t worst = static_cast<std::size_t>(
          std::max_element(missing.begin(), missing.end()) - missing.begin());
      std::string note =
          format_number(100 * fraction, 3) +
          "% of marker samples are invalid (occluded); most in " + c3d.point_labels[worst] + " (" +
          format_number(
              100.0 * static_cast<double>(missing[worst]) / static_cast<double>(c3d.frame_count),
              3) +
          "% of its frames)";
      (fraction > 0.2 ? report.warnings : report.notes).push_back(note);
    }
  }
  return report;
}

ProbeReport probe_bvh(const std::string& path) {
  BvhMotion motion = read_bvh(path);
  ProbeReport report;
  report.path = path;
  report.format = "BVH";
  ProbeStream skeleton;
  skeleton.kind = "skeleton";
  skeleton.rate_hz = motion.frame_rate();
  skeleton.frames = static_cast<std::int64_t>(motion.frame_count);
  skeleton.duration_s = static_cast<double>(motion.frame_count) * motion.frame_time_s;
  std::size_t end_sites = 0;
  for (const BvhJoint& j : motion.joints) {
    if (j.end_site) {
      ++end_sites;
    } else {
      skeleton.names.push_back(j.name);
    }
  }
  skeleton.channels = skeleton.names.size();
  skeleton.detail = std::to_string(motion.channel_count) + " channels per frame, " +
                    std::to_string(end_sites) + " end sites";
  report.streams.push_back(skeleton);
  report.timecode_source = "none: BVH records no timecode";
  report.warnings = motion.warnings;
  return report;
}

ProbeReport probe_audio(const std::string& path) {
  AudioInfo audio = read_audio_info(path);
  ProbeReport report;
  report.path = path;
  report.format = audio.container + (audio.bext ? " (Broadcast WAV)" : "");
  ProbeStream stream;
  stream.kind = "audio";
  stream.rate_hz = audio.sample_rate;
  stream.frames = audio.frames;
  stream.duration_s = audio.duration_s();
  stream.channels = static_cast<std::size_t>(audio.channels);
  stream.detail = audio.encoding;
  report.streams.push_back(stream);
  if (std::optional<StartTimecode> start = audio.start_timecode()) {
    report.start_timecode = start->timecode.to_string() + " at " + start->timecode.rate.name();
    report.timecode_source = start->source + " (" + std::to_string(start->samples_since_midnight) +
                             " samples since midnight)";
  } else {
    report.timecode_source = audio.timecode_problem();
  }
  // A channel of LTC, as an audio recorder fed by a timecode generator writes: looked for in
  // the first seconds of every channel.
  if (audio.sample_rate > 0 && audio.channels > 0) {
    std::vector<float> head =
        read_audio_samples(path, std::int64_t{audio.sample_rate} * kLtcSearchSeconds);
    if (std::optional<LtcChannel> found =
            find_ltc_channel(head, audio.channels, audio.sample_rate)) {
      const LtcTrack& ltc = found->track;
      const std::string channel = std::to_string(found->channel + 1);
      std::optional<Timecode> at_zero = ltc.timecode_at_sample(0);
      report.notes.push_back("channel " + channel + " carries LTC, " + ltc.rate.name() +
                             (ltc.rate_detected ? " (detected)" : "") + ": " +
                             at_zero->to_string() + " at the first sample");
      for (const LtcEvent& e : ltc.events)
        report.warnings.push_back("LTC on channel " + channel + ": " + e.description);
      if (!report.start_timecode) {
        report.start_timecode = at_zero->to_string() + " at " + ltc.rate.name();
        report.timecode_source = "LTC on channel " + channel;
      }
    }
  }
  if (audio.bext) {
    report.notes.push_back(
        "bext v" + std::to_string(audio.bext->version) + ": " +
        (audio.bext->originator.empty() ? "no originator" : audio.bext->originator) +
        (audio.bext->origination_date.empty()
             ? ""
             : ", recorded " + audio.bext->origination_date + " " + audio.bext->origination_time));
  }
  if (audio.ixml) {
    const IxmlMetadata& x = *audio.ixml;
    report.notes.push_back("iXML: project " + (x.project.empty() ? "-" : x.project) + ", scene " +
                           (x.scene.empty() ? "-" : x.scene) + ", take " +
                           (x.take.empty() ? "-" : x.take) + ", tape " +
                           (x.tape.empty() ? "-" : x.tape));
  }
  if (!audio.cues.empty()) {
    std::string cues;
    for (const CueMarker& c : audio.cues)
      cues += (cues.empty() ? "" : ", ") +
              (c.label.empty() ? "#" + std::to_string(c.id) : c.label) + " at sample " +
              std::to_string(c.sample);
    report.notes.push_back(std::to_string(audio.cues.size()) + " cue markers: " + cues);
  }
  if (!audio.chunks.empty()) {
    std::string chunks;
    for (std::string c : audio.chunks) {
      while (!c.empty() && c.back() == ' ') c.pop_back();  // "fmt " reads as fmt
      chunks += (chunks.empty() ? "" : " ") + c;
    }
    report.notes.push_back("chunks: " + chunks);
  }
  report.warnings = audio.warnings;
  return report;
}

bool is_audio(const std::string& head) {
  auto at = [&](std::size_t offset, const char* tag) {
    return head.size() >= offset + 4 && head.compare(offset, 4, tag) == 0;
  };
  return ((at(0, "RIFF") || at(0, "RF64") || at(0, "BW64")) && at(8, "WAVE")) || at(0, "fLaC") ||
         (at(0, "FORM") && (at(8, "AIFF") || at(8, "AIFC")));
}

}  // namespace

std::optional<StreamKind> recognise_by_header(const std::string& path) {
  std::string head = first_bytes(path, 512);
  if (head.empty()) read_file(path);  // reports a missing or unreadable file as such
  if (head.size() >= 2 && static_cast<unsigned char>(head[1]) == 0x50 &&
      static_cast<unsigned char>(head[0]) >= 2) {
    return StreamKind::markers;
  }
  std::size_t start = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (start != std::string::npos && head.compare(start, 9, "HIERARCHY") == 0)
    return StreamKind::motion;
  if (is_audio(head)) return StreamKind::audio;
  return std::nullopt;
}

ProbeReport probe_by_header(const std::string& path) {
  // Video is never known by its first bytes: it is left to formats::probe_file.
  switch (recognise_by_header(path).value_or(StreamKind::video)) {
    case StreamKind::markers:
      return probe_c3d(path);
    case StreamKind::motion:
      return probe_bvh(path);
    case StreamKind::audio:
      return probe_audio(path);
    case StreamKind::video:
      break;
  }
  throw Error(Errc::unsupported, "not a format swh reads", ErrorPosition::of(path), kFormatsRead);
}

bool has_media_extension(const std::string& path) {
  static const char* const kExtensions[] = {".wav",  ".bwf", ".rf64", ".w64", ".flac", ".aif",
                                            ".aiff", ".mov", ".mp4",  ".m4v", ".mxf",  ".avi",
                                            ".dv",   ".mkv", ".mts",  ".c3d", ".bvh"};
  const std::string extension = ascii_lowercase(std::filesystem::path(path).extension().string());
  return std::any_of(std::begin(kExtensions), std::end(kExtensions),
                     [&](const char* known) { return extension == known; });
}

const char* const kFormatsRead =
    "swh reads C3D motion capture, BVH skeleton motion, WAV, Broadcast WAV, RF64, FLAC and AIFF "
    "audio, and video FFmpeg reads (MOV, MP4, MXF, AVI, DV)";

}  // namespace swh::formats
