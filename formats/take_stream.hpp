// One delivered file of a take read as a stream for the session store: what kind it is, its
// rate, channels, length, and when it began by its own recorded timecode — the Broadcast WAV
// TimeReference or an LTC channel for audio, the tmcd track or DV packs for video, the start
// frame for C3D markers (with the session's motion-capture origin). The whole file is read,
// so that damaged or truncated media is refused before anything enters the store.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"
#include "formats/probe.hpp"

namespace swh::formats {

struct RecordedStart {
  double time_of_day_s = 0;  // of the first sample or frame
  std::string timecode;      // "10:00:00:00 at 25"
  std::string source;        // "bext TimeReference …", "LTC on channel 2", "tmcd track", ...
  // How sure the placement by it is, 0–1, when its clock says (a camera clock fitted over the
  // take's frames: capture/camera_clock.hpp); a timecode label is sure to its frame.
  std::optional<double> confidence;
};

struct TakeStream {
  StreamKind kind = StreamKind::audio;
  std::string path;       // where it is read from
  std::string file_name;  // as delivered
  std::string format;     // "WAV", "mov,mp4,…", "C3D (Intel, float)", "BVH"
  double rate_hz = 0;
  int channels = 0;
  std::int64_t frames = 0;
  double duration_s = 0;
  // Every recorded start the file carries, most exact first (bext before LTC).
  std::vector<RecordedStart> starts;
  std::string timecode_problem;  // why there is none, when `starts` is empty
  int ltc_channel = -1;          // audio: the channel that carries LTC
  // What the stream heard, mono, for cross-correlation: an audio file's first channel that is
  // not LTC, or a video's own sound track; empty for motion.
  std::vector<float> sound;
  int sound_rate = 0;
  std::string details;  // JSON of format facts kept in the catalog
  std::vector<std::string> warnings;
  // What a short file lacks ("1 of its 500 frames (0.008 s)"): it holds less than its header
  // declares. Empty for a whole file.
  std::string shortfall;
};

struct TakeStreamContext {
  FrameRate session_rate = rates::fps25;
  // The time of day of the motion-capture system's frame 0; without it C3D frame numbers place
  // nothing.
  std::optional<Timecode> mocap_origin;
  // Store a short file with what it holds (a recorder that stopped writing), rather than refuse
  // it as one that may still be written.
  bool accept_short = false;
};

// Reads the whole file. `file_name` is its delivered name (the path may be a stored object).
// Throws swh::Error naming the file: format_error for damaged media, conflict for a short one
// (unless context.accept_short: it is read as far as it goes, with a warning), unsupported for
// files that are not capture media.
TakeStream read_take_stream(const std::string& path, const std::string& file_name,
                            const TakeStreamContext& context);

}  // namespace swh::formats
