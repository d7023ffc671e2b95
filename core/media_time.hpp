// Exact conversions between video frames, seconds and audio sample positions, and time ranges.
//
// Frame f covers [f / fps, (f + 1) / fps); sample s covers [s / rate, (s + 1) / rate). The
// conversions below say which of those intervals an instant falls in, so that
// frame_containing_sample(first_sample_of_frame(f)) == f at every audio rate at or above fps.
#pragma once

#include <cstdint>

#include "core/frame_rate.hpp"
#include "core/rational.hpp"

namespace swh {

// The instant at which frame `frame` starts, in seconds since frame 0.
Rational frame_start_seconds(std::int64_t frame, const FrameRate& rate);
// The frame during which the instant `seconds` falls.
std::int64_t frame_at_seconds(const Rational& seconds, const FrameRate& rate);

// The instant at which sample `sample` starts, at `sample_rate` samples per second.
Rational sample_start_seconds(std::int64_t sample, std::int64_t sample_rate);
// The sample during which the instant `seconds` falls.
std::int64_t sample_at_seconds(const Rational& seconds, std::int64_t sample_rate);

// The first sample that starts at or after the start of frame `frame` (48 kHz at 29.97: frame 1
// starts 1601.6 samples in, so its first sample is 1602).
std::int64_t first_sample_of_frame(std::int64_t frame, const FrameRate& rate,
                                   std::int64_t sample_rate);
// The frame during which sample `sample` starts.
std::int64_t frame_containing_sample(std::int64_t sample, const FrameRate& rate,
                                     std::int64_t sample_rate);

// A half-open interval [begin, end) of exact times in seconds, so that streams at different
// rates (30000/1001 video, 48 kHz audio, 120 Hz motion) can be intersected without rounding.
struct TimeRange {
  Rational begin;
  Rational end;

  // Throws swh::Error (invalid_argument) if end < begin.
  static TimeRange of(Rational begin, Rational end);
  static TimeRange of_frames(std::int64_t first_frame, std::int64_t frame_count,
                             const FrameRate& rate);
  static TimeRange of_samples(std::int64_t first_sample, std::int64_t sample_count,
                              std::int64_t sample_rate);

  Rational duration() const { return end - begin; }
  bool empty() const { return !(begin < end); }
  bool contains(const Rational& t) const { return begin <= t && t < end; }

  friend bool operator==(const TimeRange&, const TimeRange&) = default;
};

bool overlaps(const TimeRange& a, const TimeRange& b);
// The common part of a and b; an empty range at max(begin) when they do not overlap.
TimeRange intersection(const TimeRange& a, const TimeRange& b);
// The smallest range holding both.
TimeRange hull(const TimeRange& a, const TimeRange& b);

}  // namespace swh
