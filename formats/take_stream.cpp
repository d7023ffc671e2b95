// Reading each kind of capture file as a stream of a take.
#include "formats/take_stream.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/json_text.hpp"
#include "core/media_time.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/ltc.hpp"
#include "formats/video.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

double time_of_day(const Timecode& timecode) {
  return frame_start_seconds(timecode.frame_count(), timecode.rate).to_double();
}

std::string label_at(const Timecode& timecode) {
  return timecode.to_string() + " at " + timecode.rate.name();
}

[[noreturn]] void refuse(const std::string& path, const std::string& what,
                         const std::string& hint) {
  ErrorPosition where;
  where.source = path;
  throw Error(Errc::format_error, what, where, hint);
}

// "1 of its 500 frames (0.008 s)".
std::string frames_lacking(std::int64_t missing, std::int64_t held, double rate_hz) {
  char seconds[48] = "";
  if (rate_hz > 0)
    std::snprintf(seconds, sizeof seconds, " (%.3f s)", static_cast<double>(missing) / rate_hz);
  return std::to_string(missing) + " of its " + std::to_string(missing + held) + " frames" +
         seconds;
}

void read_audio_stream(TakeStream& s, const TakeStreamContext& context) {
  AudioInfo info = read_audio_info(s.path);
  if (!info.truncation.empty()) s.shortfall = "the end of its data: " + info.truncation;
  s.format = info.container;
  s.rate_hz = info.sample_rate;
  s.channels = info.channels;
  s.frames = info.frames;
  s.duration_s = info.duration_s();
  s.warnings = info.warnings;
  std::vector<float> samples = read_audio_samples(s.path);
  if (static_cast<std::int64_t>(samples.size()) != info.frames * info.channels) {
    refuse(
        s.path,
        "only " +
            std::to_string(samples.size() / static_cast<std::size_t>(std::max(info.channels, 1))) +
            " of the " + std::to_string(info.frames) + " samples the header promises could be read",
        "the file is damaged or still being written; ingest it again once it is complete");
  }
  if (std::optional<StartTimecode> start = info.start_timecode()) {
    s.starts.push_back({static_cast<double>(start->samples_since_midnight) / info.sample_rate,
                        label_at(start->timecode), start->source, std::nullopt});
  }
  const std::size_t head =
      std::min(samples.size(), static_cast<std::size_t>(info.sample_rate) * kLtcSearchSeconds *
                                   static_cast<std::size_t>(info.channels));
  if (std::optional<LtcChannel> ltc = find_ltc_channel(std::span<const float>(samples.data(), head),
                                                       info.channels, info.sample_rate)) {
    s.ltc_channel = ltc->channel;
    std::optional<double> frame = ltc->track.frame_at_sample(0);
    std::optional<Timecode> label = ltc->track.timecode_at_sample(0);
    s.starts.push_back({*frame / ltc->track.rate.fps.to_double(), label_at(*label),
                        "LTC on channel " + std::to_string(ltc->channel + 1), std::nullopt});
    if (!(ltc->track.rate == context.session_rate)) {
      s.warnings.push_back("LTC runs at " + ltc->track.rate.name() + ", the session at " +
                           context.session_rate.name());
    }
    for (const LtcEvent& e : ltc->track.events)
      s.warnings.push_back("LTC on channel " + std::to_string(ltc->channel + 1) + ": " +
                           e.description);
  }
  if (s.starts.empty()) s.timecode_problem = info.timecode_problem();
  int speech = s.ltc_channel == 0 && info.channels > 1 ? 1 : 0;
  if (!(s.ltc_channel == 0 && info.channels == 1)) {
    s.sound.reserve(static_cast<std::size_t>(info.frames));
    for (std::size_t i = static_cast<std::size_t>(speech); i < samples.size();
         i += static_cast<std::size_t>(info.channels))
      s.sound.push_back(samples[i]);
    s.sound_rate = info.sample_rate;
  }
  nlohmann::json details = {
      {"container", info.container}, {"encoding", info.encoding}, {"chunks", info.chunks}};
  if (s.ltc_channel >= 0) details["ltc_channel"] = s.ltc_channel + 1;
  if (info.bext) {
    details["bext"] = {
        {"originator", info.bext->originator},
        {"originator_reference", info.bext->originator_reference},
        {"origination", info.bext->origination_date + " " + info.bext->origination_time},
        {"time_reference", info.bext->time_reference},
        {"description", info.bext->description}};
  }
  if (info.ixml) {
    details["ixml"] = {{"project", info.ixml->project},
                       {"scene", info.ixml->scene},
                       {"take", info.ixml->take},
                       {"tape", info.ixml->tape},
                       {"note", info.ixml->note},
                       {"timecode_rate", info.ixml->timecode_rate},
                       {"timecode_flag", info.ixml->timecode_flag}};
  }
  s.details = json_text(details);
}

void read_video_stream(TakeStream& s) {
  VideoInfo info = read_video_info(s.path);
  if (!info.video)
    refuse(s.path, "the file has no video stream",
           "ingest camcorder video, audio, C3D or BVH files");
  s.format = info.container;
  s.rate_hz = info.video->frame_rate.to_double();
  s.channels = 1;
  s.frames = info.video->frames;
  s.duration_s = info.video->duration_s;
  s.warnings = info.warnings;
  if (std::optional<Timecode> start = info.start_timecode()) {
    s.starts.push_back({time_of_day(*start), label_at(*start), info.timecode_origin, std::nullopt});
  } else {
    s.timecode_problem = info.timecode_problem();
  }
  if (info.audio) {
    VideoAudio sound = read_video_audio(s.path);
    s.sound = std::move(sound.mono);
    s.sound_rate = sound.sample_rate;
  }
  nlohmann::json details = {{"container", info.container},
                            {"codec", info.video->codec},
                            {"width", info.video->width},
                            {"height", info.video->height},
                            {"frame_rate", info.video->frame_rate.to_string()}};
  if (info.audio)
    details["audio"] = {{"codec", info.audio->codec},
                        {"sample_rate", info.audio->sample_rate},
                        {"channels", info.audio->channels}};
  s.details = json_text(details);
}

void read_marker_stream(TakeStream& s, const TakeStreamContext& context) {
  C3dFile c3d = read_c3d(s.path);
  s.format = std::string("C3D (") + c3d_processor_name(c3d.processor) + ", " +
             (c3d.storage == C3dStorage::real ? "float" : "int16") + ")";
  s.rate_hz = c3d.point_rate;
  s.channels = static_cast<int>(c3d.point_count());
  s.frames = c3d.frame_count;
  s.duration_s = c3d.point_rate > 0 ? static_cast<double>(c3d.frame_count) / c3d.point_rate : 0;
  s.warnings = c3d.warnings;
  if (c3d.missing_frames > 0)
    s.shortfall = frames_lacking(c3d.missing_frames, c3d.frame_count, c3d.point_rate);
  if (c3d.point_rate <= 0) {
    s.timecode_problem = "the C3D gives no frame rate";
  } else if (!context.mocap_origin) {
    s.timecode_problem =
        "C3D frame numbers place a take only with the session's motion-capture origin "
        "(`swh session create --mocap-origin HH:MM:SS:FF`)";
  } else {
    const double at =
        time_of_day(*context.mocap_origin) + static_cast<double>(c3d.first_frame) / c3d.point_rate;
    Timecode label = Timecode::from_frame_count(
        frame_at_seconds(Rational::of(static_cast<std::int64_t>(std::llround(at * 1e6)), 1000000),
                         context.session_rate),
        context.session_rate);
    s.starts.push_back({at, label_at(label),
                        "C3D first frame " + std::to_string(c3d.first_frame) + " at " +
                            std::to_string(static_cast<int>(std::lround(c3d.point_rate))) +
                            " Hz from the session's mocap origin " +
                            context.mocap_origin->to_string(),
                        std::nullopt});
  }
  s.details = json_text({{"format", s.format},
                         {"first_frame", c3d.first_frame},
                         {"units", c3d.point_units},
                         {"labels", c3d.point_labels},
                         {"analog_channels", c3d.analog_channel_count()},
                         {"analog_rate", c3d.analog_rate}});
}

void read_motion_stream(TakeStream& s) {
  BvhMotion bvh = read_bvh(s.path);
  s.format = "BVH";
  s.rate_hz = bvh.frame_rate();
  s.channels = static_cast<int>(std::count_if(bvh.joints.begin(), bvh.joints.end(),
                                              [](const BvhJoint& j) { return !j.end_site; }));
  s.frames = static_cast<std::int64_t>(bvh.frame_count);
  s.duration_s = static_cast<double>(bvh.frame_count) * bvh.frame_time_s;
  s.warnings = bvh.warnings;
  if (bvh.missing_frames > 0)
    s.shortfall = frames_lacking(static_cast<std::int64_t>(bvh.missing_frames),
                                 static_cast<std::int64_t>(bvh.frame_count), s.rate_hz);
  s.timecode_problem = "BVH carries no timecode";
  s.details = json_text({{"frame_time_s", bvh.frame_time_s}, {"channels", bvh.channel_count}});
}

}  // namespace

TakeStream read_take_stream(const std::string& path, const std::string& file_name,
                            const TakeStreamContext& context) {
  std::optional<StreamKind> kind = recognise_stream(path);
  if (!kind) {
    ErrorPosition where;
    where.source = path;
    if (has_media_extension(file_name)) {
      throw Error(Errc::format_error,
                  "the file is named as media but its contents are not readable media", where,
                  "it is damaged or incomplete: copy it again from the device");
    }
    throw Error(Errc::unsupported, "not capture media", where, kFormatsRead);
  }
  TakeStream s;
  s.kind = *kind;
  s.path = path;
  s.file_name = file_name;
  switch (*kind) {
    case StreamKind::audio:
      read_audio_stream(s, context);
      break;
    case StreamKind::video:
      read_video_stream(s);
      break;
    case StreamKind::markers:
      read_marker_stream(s, context);
      break;
    case StreamKind::motion:
      read_motion_stream(s);
      break;
  }
  if (s.duration_s <= 0) {
    ErrorPosition where;
    where.source = path;
    throw Error(Errc::format_error, "the file holds no samples or frames", where,
                "the recording is empty: check the device");
  }
  if (!s.shortfall.empty()) {
    if (!context.accept_short) {
      ErrorPosition where;
      where.source = path;
      throw Error(Errc::conflict,
                  "the file is short: it lacks " + s.shortfall +
                      " (its header declares more than it holds, as in a file still being "
                      "written)",
                  where,
                  "ingest it again once the recorder has closed it; if it is complete as it is "
                  "(the recorder stopped), ingest it with --accept-short");
    }
    s.warnings.push_back("stored short: the file lacks " + s.shortfall +
                         "; what it holds is stored, nothing is made up for the rest");
  }
  return s;
}

}  // namespace swh::formats
