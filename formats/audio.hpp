// Audio files of the capture day: WAV, Broadcast WAV, RF64, FLAC, AIFF (any bit depth and
// channel count) read through libsndfile, with the metadata field recorders write parsed from
// the RIFF chunks themselves: bext (EBU Tech 3285: TimeReference, originator, origination date
// and time, coding history), iXML (TIMECODE_RATE, TIMECODE_FLAG, scene, take, tape), cue
// markers and their labels. The start timecode of a file is its TimeReference placed at its
// iXML rate. A Broadcast WAV writer (RF64 past 4 GiB) writes bext and iXML.
//
//   AudioInfo take = read_audio_info("A101_1.WAV");
//   take.start_timecode()   // 12:39:59:00 at 23.976, from bext TimeReference and iXML rate
//   std::vector<float> ltc = read_audio_channel("A101_1.WAV", 1);
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"

namespace swh::formats {

struct BroadcastExtension {  // the bext chunk
  std::string description;
  std::string originator;
  std::string originator_reference;
  std::string origination_date;      // yyyy-mm-dd
  std::string origination_time;      // hh:mm:ss
  std::uint64_t time_reference = 0;  // samples since midnight
  int version = 0;
  std::string umid;  // hex, empty when all zero
  std::string coding_history;
};

struct IxmlMetadata {
  std::string project, scene, take, tape, note;
  std::string timecode_rate;                            // as written: "24000/1001"
  std::string timecode_flag;                            // "DF" or "NDF"
  std::optional<std::uint64_t> samples_since_midnight;  // TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_*
  std::optional<int> timestamp_sample_rate;
  std::string xml;  // the whole document

  // The frame rate the recorder's timecode ran at, if iXML says (throws nothing: nullopt when
  // the text is absent or not a rate swh knows).
  std::optional<FrameRate> frame_rate() const;
};

struct CueMarker {
  std::uint32_t id = 0;
  std::uint64_t sample = 0;
  std::string label;  // from LIST/adtl/labl, if any
};

struct StartTimecode {
  Timecode timecode;
  std::uint64_t samples_since_midnight = 0;
  std::string source;  // "bext TimeReference at the iXML TIMECODE_RATE 24000/1001 NDF"
};

struct AudioInfo {
  std::string source;
  std::string container;  // "WAV", "RF64", "FLAC", "AIFF", ...
  std::string encoding;   // "PCM 24-bit", "float 32-bit", ...
  int sample_rate = 0;
  int channels = 0;
  std::int64_t frames = 0;          // samples per channel
  std::vector<std::string> chunks;  // RIFF chunk ids in file order, for WAV and RF64
  std::optional<BroadcastExtension> bext;
  std::optional<IxmlMetadata> ixml;
  std::vector<CueMarker> cues;
  std::vector<std::string> warnings;
  // What a chunk that runs past the end of the file lacks ("chunk 'data' at byte 36 claims …");
  // empty for a whole file. The samples that are there are read.
  std::string truncation;

  double duration_s() const {
    return sample_rate > 0 ? static_cast<double>(frames) / sample_rate : 0;
  }
  // The TimeReference (bext, else iXML) at the iXML rate; nullopt when the file carries no
  // timecode or no rate to read it at — `timecode_problem()` says which.
  std::optional<StartTimecode> start_timecode() const;
  std::string timecode_problem() const;
};

// Throws swh::Error (not_found, io_error, format_error with the byte offset).
AudioInfo read_audio_info(const std::string& path);
// The samples (all, or the first `max_frames` per channel), interleaved, as floats in [-1, 1].
std::vector<float> read_audio_samples(const std::string& path, std::int64_t max_frames = -1);
// One channel (0-based), as floats in [-1, 1].
std::vector<float> read_audio_channel(const std::string& path, int channel);

struct BroadcastWavOptions {
  int sample_rate = 48000;
  int channels = 1;
  int bits = 24;  // 16, 24 or 32 (PCM), 32 (floating point)
  std::optional<BroadcastExtension> bext;
  std::optional<IxmlMetadata> ixml;  // written from its fields (not `xml`)
  bool rf64 = false;                 // RF64 even below 4 GiB (it is chosen above regardless)
  // IEEE float samples (WAVE_FORMAT_IEEE_FLOAT, 32 bits), as synthesized audio is written:
  // neither clipped nor quantized.
  bool floating_point = false;

  // 32-bit float, no metadata: how swh writes what it synthesizes.
  static BroadcastWavOptions float32(int sample_rate, int channels = 1) {
    BroadcastWavOptions o;
    o.sample_rate = sample_rate;
    o.channels = channels;
    o.bits = 32;
    o.floating_point = true;
    return o;
  }
};

// Writes interleaved samples as Broadcast WAV (with bext and iXML when given); PCM clips them to
// [-1, 1], float keeps them as they are; RF64 when the data passes 4 GiB.
void write_broadcast_wav(const std::string& path, std::span<const float> interleaved,
                         const BroadcastWavOptions& options);

}  // namespace swh::formats
