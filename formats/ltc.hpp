// SMPTE linear timecode (LTC) carried as audio, decoded and encoded through libltc. The decoder
// turns one audio channel into the timecode of each sample position, at a rate it detects from
// the signal (24, 23.976, 25, 29.97 drop-frame or not, 30) or is given, and reports drop-outs,
// jumps and reverse play. The encoder writes LTC for tests and the capture simulator.
//
//   LtcDecoder decoder(48000);                      // streaming, as libltc: write, then finish
//   decoder.write(block);                           // any number of times
//   LtcTrack track = decoder.finish();
//   track.frame_at_sample(0)                        // continuous frame count at the first sample
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"

struct LTCDecoder;

namespace swh::formats {

struct LtcFrame {
  Timecode timecode;
  std::int64_t first_sample = 0;  // where its 80 bits begin in the channel
  std::int64_t last_sample = 0;
  bool reverse = false;  // read backwards (the tape ran in reverse)
  std::uint32_t user_bits = 0;
};

struct LtcEvent {
  enum class Kind { dropout, jump, reverse, bad_label };
  Kind kind;
  std::int64_t sample = 0;
  std::string description;
};

struct LtcTrack {
  int sample_rate = 0;
  FrameRate rate;
  bool rate_detected = false;  // false when the caller gave it
  std::vector<LtcFrame> frames;
  std::vector<LtcEvent> events;

  bool empty() const { return frames.empty(); }
  double samples_per_frame() const;  // of the rate at the sample rate
  // The frame count since midnight (fractional within a frame) at a sample position, from the
  // nearest decoded frame; nullopt when nothing was decoded.
  std::optional<double> frame_at_sample(std::int64_t sample) const;
  // The label of the frame under the sample, extrapolated from the nearest decoded frame.
  std::optional<Timecode> timecode_at_sample(std::int64_t sample) const;
};

class LtcDecoder {
 public:
  // `rate`: the frame rate if known; otherwise it is detected in finish().
  explicit LtcDecoder(int sample_rate, std::optional<FrameRate> rate = std::nullopt);
  ~LtcDecoder();
  LtcDecoder(const LtcDecoder&) = delete;
  LtcDecoder& operator=(const LtcDecoder&) = delete;

  void write(std::span<const float> samples);                   // floats in [-1, 1]
  void write_unsigned8(std::span<const std::uint8_t> samples);  // raw 8-bit unsigned audio
  // Throws swh::Error (format_error) when frames were found but fit no LTC rate.
  LtcTrack finish();

 private:
  struct Raw {
    int hours, minutes, seconds, frames;
    bool drop_frame;
    std::int64_t first, last;
    bool reverse;
    std::uint32_t user_bits;
  };
  void drain();
  template <typename Sample, typename Write>
  void feed(std::span<const Sample> samples, Write write_block);

  LTCDecoder* decoder_ = nullptr;
  int sample_rate_;
  std::optional<FrameRate> rate_;
  std::int64_t position_ = 0;
  std::vector<Raw> raw_;
};

LtcTrack decode_ltc(std::span<const float> samples, int sample_rate,
                    std::optional<FrameRate> rate = std::nullopt);

struct LtcChannel {
  int channel = 0;  // 0-based
  LtcTrack track;
};
// How far into a recording LTC is looked for: a recorder writes it from its first frame.
inline constexpr int kLtcSearchSeconds = 10;

// The first channel of interleaved audio that carries LTC: at least five frames decoded at an
// LTC rate. nullopt when none does.
std::optional<LtcChannel> find_ltc_channel(std::span<const float> interleaved, int channels,
                                           int sample_rate);

// `frame_count` frames of LTC from `start`, at `sample_rate`, peak `amplitude` (0–1).
std::vector<float> encode_ltc(const Timecode& start, std::int64_t frame_count, int sample_rate,
                              float amplitude = 0.5f);

}  // namespace swh::formats
