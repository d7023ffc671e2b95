// Piecewise-linear monotone time warps.
#include "synth/time_warp.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace swh::synth {
namespace {

// Landmarks closer than this are one: a single peak, or a peak on the phrase's edge.
constexpr double kSameLandmark_s = 0.02;

void check_increasing(const std::vector<double>& times, const char* which) {
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) {
      throw Error(Errc::invalid_argument,
                  std::string(which) + " landmark " + std::to_string(i) + " is not a finite time");
    }
    if (i > 0 && !(times[i] > times[i - 1])) {
      throw Error(Errc::invalid_argument,
                  std::string(which) + " landmarks must increase strictly, but landmark " +
                      std::to_string(i) + " at " + std::to_string(times[i]) +
                      " s does not come after " + std::to_string(times[i - 1]) + " s");
    }
  }
}

// Maps `t` through the polyline (from[i] → to[i]), extending the end segments.
double interpolate(const std::vector<double>& from, const std::vector<double>& to, double t) {
  auto upper = std::upper_bound(from.begin(), from.end(), t);
  std::size_t i = static_cast<std::size_t>(upper - from.begin());
  i = std::clamp<std::size_t>(i, 1, from.size() - 1);
  double slope = (to[i] - to[i - 1]) / (from[i] - from[i - 1]);
  return to[i - 1] + (t - from[i - 1]) * slope;
}

}  // namespace

TimeWarp TimeWarp::through(std::vector<double> source_s, std::vector<double> target_s) {
  if (source_s.size() != target_s.size() || source_s.size() < 2) {
    throw Error(Errc::invalid_argument,
                "a time warp needs the same number (at least 2) of source and target landmarks, "
                "not " +
                    std::to_string(source_s.size()) + " and " + std::to_string(target_s.size()));
  }
  check_increasing(source_s, "source");
  check_increasing(target_s, "target");
  return TimeWarp(std::move(source_s), std::move(target_s));
}

double TimeWarp::to_target(double source_s) const {
  return interpolate(source_, target_, source_s);
}

double TimeWarp::to_source(double target_s) const {
  return interpolate(target_, source_, target_s);
}

std::vector<double> TimeWarp::log_rates() const {
  std::vector<double> rates;
  for (std::size_t i = 1; i < source_.size(); ++i) {
    rates.push_back(std::log((target_[i] - target_[i - 1]) / (source_[i] - source_[i - 1])));
  }
  return rates;
}

TimeWarp phrase_warp(double clip_start_s, double clip_first_s, double clip_last_s,
                     double clip_end_s, double start_s, double first_s, double last_s,
                     double end_s) {
  std::vector<double> from = {clip_start_s}, to = {start_s};
  const double pairs[][2] = {{clip_first_s, first_s}, {clip_last_s, last_s}, {clip_end_s, end_s}};
  for (const auto& [f, t] : pairs) {
    if (f - from.back() < kSameLandmark_s || t - to.back() < kSameLandmark_s) {
      if (&f == &pairs[2][0]) {  // the phrase's end always counts: it replaces the last kept
        from.back() = std::max(from.back(), f);
        to.back() = std::max(to.back(), t);
        if (from.size() == 1) {
          from.push_back(f + kSameLandmark_s);
          to.push_back(t + kSameLandmark_s);
        }
      }
      continue;
    }
    from.push_back(f);
    to.push_back(t);
  }
  return TimeWarp::through(from, to);
}

}  // namespace swh::synth
