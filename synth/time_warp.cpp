// Piecewise-linear monotone time warps.
#include "synth/time_warp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "swh/error.hpp"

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

// The landmark pairs of a phrase warp, without allocating: unit selection asks for them for
// every pair of candidates.
struct PhraseLandmarks {
  std::array<double, 4> from{}, to{};
  std::size_t count = 1;
};

PhraseLandmarks phrase_landmarks(double clip_start_s, double clip_first_s, double clip_last_s,
                                 double clip_end_s, double start_s, double first_s, double last_s,
                                 double end_s) {
  PhraseLandmarks l;
  l.from[0] = clip_start_s;
  l.to[0] = start_s;
  const double pairs[][2] = {{clip_first_s, first_s}, {clip_last_s, last_s}, {clip_end_s, end_s}};
  for (const auto& [f, t] : pairs) {
    const bool end = &f == &pairs[2][0];
    if (f - l.from[l.count - 1] < kSameLandmark_s || t - l.to[l.count - 1] < kSameLandmark_s) {
      if (!end) continue;
      // The phrase's end always counts: it replaces the last kept (or follows the start).
      if (l.count == 1) {
        l.from[l.count] = f + kSameLandmark_s;
        l.to[l.count++] = t + kSameLandmark_s;
      } else {
        l.from[l.count - 1] = std::max(l.from[l.count - 1], f);
        l.to[l.count - 1] = std::max(l.to[l.count - 1], t);
      }
      continue;
    }
    l.from[l.count] = f;
    l.to[l.count++] = t;
  }
  return l;
}

TimeWarp phrase_warp(double clip_start_s, double clip_first_s, double clip_last_s,
                     double clip_end_s, double start_s, double first_s, double last_s,
                     double end_s) {
  const PhraseLandmarks l = phrase_landmarks(clip_start_s, clip_first_s, clip_last_s, clip_end_s,
                                             start_s, first_s, last_s, end_s);
  return TimeWarp::through(std::vector<double>(l.from.begin(), l.from.begin() + l.count),
                           std::vector<double>(l.to.begin(), l.to.begin() + l.count));
}

double phrase_warp_squared_log_rates(double clip_start_s, double clip_first_s, double clip_last_s,
                                     double clip_end_s, double start_s, double first_s,
                                     double last_s, double end_s) {
  const PhraseLandmarks l = phrase_landmarks(clip_start_s, clip_first_s, clip_last_s, clip_end_s,
                                             start_s, first_s, last_s, end_s);
  double sum = 0;
  for (std::size_t i = 1; i < l.count; ++i) {
    const double rate = std::log((l.to[i] - l.to[i - 1]) / (l.from[i] - l.from[i - 1]));
    sum += rate * rate;
  }
  return sum;
}

}  // namespace swh::synth
