// Frame, sample and second conversions in exact rational arithmetic.
#include "core/media_time.hpp"

#include <algorithm>

#include "swh/error.hpp"

namespace swh {
namespace {

void check_sample_rate(std::int64_t sample_rate) {
  if (sample_rate <= 0) {
    throw Error(Errc::invalid_argument,
                "sample rate " + std::to_string(sample_rate) + " Hz is not positive", {},
                "give the audio rate in samples per second, e.g. 48000");
  }
}

}  // namespace

Rational frame_start_seconds(std::int64_t frame, const FrameRate& rate) {
  return Rational::of(frame) / rate.fps;
}

std::int64_t frame_at_seconds(const Rational& seconds, const FrameRate& rate) {
  return floor(seconds * rate.fps);
}

Rational sample_start_seconds(std::int64_t sample, std::int64_t sample_rate) {
  check_sample_rate(sample_rate);
  return Rational::of(sample, sample_rate);
}

std::int64_t sample_at_seconds(const Rational& seconds, std::int64_t sample_rate) {
  check_sample_rate(sample_rate);
  return floor(seconds * Rational::of(sample_rate));
}

std::int64_t first_sample_of_frame(std::int64_t frame, const FrameRate& rate,
                                   std::int64_t sample_rate) {
  check_sample_rate(sample_rate);
  return ceil(frame_start_seconds(frame, rate) * Rational::of(sample_rate));
}

std::int64_t frame_containing_sample(std::int64_t sample, const FrameRate& rate,
                                     std::int64_t sample_rate) {
  return frame_at_seconds(sample_start_seconds(sample, sample_rate), rate);
}

TimeRange TimeRange::of(Rational begin, Rational end) {
  if (end < begin) {
    throw Error(Errc::invalid_argument, "time range ends at " + to_decimal_string(end) +
                                            " s, before it begins at " + to_decimal_string(begin) +
                                            " s");
  }
  return TimeRange{begin, end};
}

TimeRange TimeRange::of_frames(std::int64_t first_frame, std::int64_t frame_count,
                               const FrameRate& rate) {
  return of(frame_start_seconds(first_frame, rate),
            frame_start_seconds(first_frame + frame_count, rate));
}

TimeRange TimeRange::of_samples(std::int64_t first_sample, std::int64_t sample_count,
                                std::int64_t sample_rate) {
  return of(sample_start_seconds(first_sample, sample_rate),
            sample_start_seconds(first_sample + sample_count, sample_rate));
}

bool overlaps(const TimeRange& a, const TimeRange& b) {
  return !intersection(a, b).empty();
}

TimeRange intersection(const TimeRange& a, const TimeRange& b) {
  Rational begin = std::max(a.begin, b.begin);
  Rational end = std::min(a.end, b.end);
  return TimeRange{begin, std::max(begin, end)};
}

TimeRange hull(const TimeRange& a, const TimeRange& b) {
  return TimeRange{std::min(a.begin, b.begin), std::max(a.end, b.end)};
}

}  // namespace swh
