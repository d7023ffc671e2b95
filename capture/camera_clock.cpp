#include "capture/camera_clock.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>

#include "core/media_time.hpp"
#include "swh/error.hpp"

namespace swh::capture {
namespace {

constexpr double kRateFitMinSpanS = 10.0;
constexpr double kLargestRateError = 1e-3;

// Twice the signed area of the triangle (a, b, c); positive when c lies left of a -> b. Long
// double: the products of nanosecond spans of minutes exceed 64 bits.
long double turn(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by,
                 std::int64_t cx, std::int64_t cy) {
  return static_cast<long double>(bx - ax) * static_cast<long double>(cy - ay) -
         static_cast<long double>(by - ay) * static_cast<long double>(cx - ax);
}

}  // namespace

std::int64_t CameraClockFit::real_time_ns(const ClockSample& frame) const {
  if (source == ClockSource::driver) return frame.host_ns;
  const double x = source == ClockSource::camera
                       ? static_cast<double>(frame.device_ns.value_or(x0_ns) - x0_ns)
                       : static_cast<double>(frame.frame_id - first_frame_id) * 1e9 / nominal_fps;
  return origin_ns + std::llround(rate * x);
}

CameraClock::CameraClock(ClockSource source, double nominal_fps)
    : source_(source), nominal_fps_(nominal_fps) {
  if (!(nominal_fps > 0 && nominal_fps < 10000)) {
    throw Error(Errc::invalid_argument,
                "a camera's frame rate must be positive, not " + std::to_string(nominal_fps), {},
                "give the rate the camera was set to");
  }
}

void CameraClock::add(const ClockSample& sample) {
  if (source_ == ClockSource::camera && !sample.device_ns) {
    throw Error(Errc::invalid_argument,
                "frame " + std::to_string(sample.frame_id) + " has no camera timestamp", {},
                "a camera without timestamps is placed by host arrival");
  }
  if (!xs_.empty() && sample.frame_id <= last_frame_id_) {
    throw Error(Errc::invalid_argument,
                "frame " + std::to_string(sample.frame_id) + " comes after frame " +
                    std::to_string(last_frame_id_),
                {}, "give frames in the order the camera sent them");
  }
  if (xs_.empty()) {
    first_frame_id_ = sample.frame_id;
    x0_ns_ = sample.device_ns.value_or(0);
    host0_ns_ = sample.host_ns;
  }
  const std::int64_t x = source_ == ClockSource::camera
                             ? *sample.device_ns - x0_ns_
                             : std::llround(static_cast<double>(sample.frame_id - first_frame_id_) *
                                            1e9 / nominal_fps_);
  if (!xs_.empty() && x <= xs_.back()) {
    throw Error(Errc::invalid_argument,
                "the camera's timestamp of frame " + std::to_string(sample.frame_id) +
                    " is not after the one before",
                {}, "a camera that restarted its clock starts a new take");
  }
  last_frame_id_ = sample.frame_id;
  const std::int64_t y = sample.host_ns - host0_ns_;
  xs_.push_back(x);
  ys_.push_back(y);
  // Andrew's monotone chain, lower half: the x come in increasing order.
  const std::size_t i = xs_.size() - 1;
  while (hull_.size() >= 2) {
    const std::size_t a = hull_[hull_.size() - 2], b = hull_.back();
    if (turn(xs_[a], ys_[a], xs_[b], ys_[b], x, y) > 0) break;
    hull_.pop_back();
  }
  hull_.push_back(i);
}

CameraClockFit CameraClock::fit() const {
  if (xs_.empty()) {
    throw Error(Errc::invalid_argument, "no frames to fit the camera's clock to", {},
                "record at least one frame");
  }
  CameraClockFit fit;
  fit.source = source_;
  fit.x0_ns = x0_ns_;
  fit.first_frame_id = first_frame_id_;
  fit.nominal_fps = nominal_fps_;
  fit.samples = xs_.size();
  fit.span_s = static_cast<double>(xs_.back()) * 1e-9;
  // The line under every point closest to them all (the least sum of distances above it) runs
  // along the hull's edge over the points' mean x; over a short span, or where that edge is
  // steeper than a clock can drift, the rate is 1 and the line touches the lowest point.
  double mean_x = 0;
  for (std::int64_t x : xs_) mean_x += static_cast<double>(x);
  mean_x /= static_cast<double>(xs_.size());
  double rate = 1.0, intercept = 0;  // y = intercept + rate * x
  bool fitted = false;
  if (fit.span_s >= kRateFitMinSpanS && hull_.size() >= 2) {
    std::size_t k = 0;
    while (k + 2 < hull_.size() && static_cast<double>(xs_[hull_[k + 1]]) < mean_x) ++k;
    const std::size_t a = hull_[k], b = hull_[k + 1];
    const double slope =
        static_cast<double>(ys_[b] - ys_[a]) / static_cast<double>(xs_[b] - xs_[a]);
    if (std::abs(slope - 1.0) <= kLargestRateError) {
      rate = slope;
      intercept = static_cast<double>(ys_[a]) - slope * static_cast<double>(xs_[a]);
      fitted = true;
    }
  }
  if (!fitted) {
    intercept = static_cast<double>(ys_[0] - xs_[0]);
    for (std::size_t i = 1; i < xs_.size(); ++i)
      intercept = std::min(intercept, static_cast<double>(ys_[i] - xs_[i]));
  }
  fit.rate = rate;
  fit.origin_ns = host0_ns_ + std::llround(intercept);
  double sum = 0, sum_squares = 0;
  for (std::size_t i = 0; i < xs_.size(); ++i) {
    const double above =
        (static_cast<double>(ys_[i]) - intercept - rate * static_cast<double>(xs_[i])) * 1e-9;
    sum += above;
    sum_squares += above * above;
  }
  const double n = static_cast<double>(xs_.size());
  fit.jitter_s = std::sqrt(std::max(0.0, sum_squares / n - (sum / n) * (sum / n)));
  return fit;
}

int local_utc_offset_s(std::int64_t real_time_ns) {
  const time_t t = static_cast<time_t>(real_time_ns / 1'000'000'000);
  tm local{};
  localtime_r(&t, &local);
  return static_cast<int>(local.tm_gmtoff);
}

double time_of_day_s(std::int64_t real_time_ns, int utc_offset_s) {
  constexpr std::int64_t kDayNs = 86'400'000'000'000;
  std::int64_t in_day = (real_time_ns + std::int64_t{utc_offset_s} * 1'000'000'000) % kDayNs;
  if (in_day < 0) in_day += kDayNs;
  return static_cast<double>(in_day) * 1e-9;
}

Timecode timecode_at(double time_of_day_s, const FrameRate& rate) {
  const std::int64_t micro = std::llround(time_of_day_s * 1e6);
  const std::int64_t frame = frame_at_seconds(Rational::of(micro, 1'000'000), rate);
  return Timecode::from_frame_count(frame, rate);
}

double clock_confidence(const CameraClockFit& fit, double nominal_fps) {
  const double period = 1.0 / nominal_fps;
  const double steadiness = std::clamp(1.0 - fit.jitter_s / period, 0.0, 1.0);
  const double enough = std::min(1.0, static_cast<double>(fit.samples) / (nominal_fps * 2));
  const double ceiling = fit.source == ClockSource::host_arrival ? 0.6 : 0.9;
  return ceiling * (0.5 + 0.5 * steadiness) * (0.5 + 0.5 * enough);
}

}  // namespace swh::capture
