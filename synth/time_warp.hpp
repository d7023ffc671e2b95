// Piecewise-linear time warps: how a motion unit's clock is bent so that its landmarks (gesture
// strokes, phrase ends) land on the speech's landmarks (pitch accents). Section 3.3 of the
// paper penalises the log of the warp's rate change; log_rates() gives those terms.
//
//   TimeWarp warp = TimeWarp::through({0.0, 0.42, 1.1}, {0.0, 0.50, 1.1});
//   warp.to_target(0.42);  // 0.50: the stroke now meets the accent
#pragma once

#include <vector>

namespace swh::synth {

class TimeWarp {
 public:
  // Landmark times in the source and where they must land; both strictly increasing and of
  // the same size, at least 2. Throws swh::Error (invalid_argument) otherwise.
  static TimeWarp through(std::vector<double> source_s, std::vector<double> target_s);

  // Outside the landmarks the warp continues with the slope of its nearest segment.
  double to_target(double source_s) const;
  double to_source(double target_s) const;

  // log(target duration / source duration) of each segment between landmarks.
  std::vector<double> log_rates() const;

  const std::vector<double>& source_landmarks() const { return source_; }
  const std::vector<double>& target_landmarks() const { return target_; }

 private:
  TimeWarp(std::vector<double> source, std::vector<double> target)
      : source_(std::move(source)), target_(std::move(target)) {}

  std::vector<double> source_;
  std::vector<double> target_;
};

// The warp that lays a motion clip's landmarks on its speech's: phrase start, first and last
// peaks, phrase end, each pair kept only where both are at least 20 ms after the one kept
// before (the phrase's end always counts). Unit selection's delivery cost penalises its log
// rates; realization plays the motion through it.
TimeWarp phrase_warp(double clip_start_s, double clip_first_s, double clip_last_s,
                     double clip_end_s, double start_s, double first_s, double last_s,
                     double end_s);
// Σ log(rate)² over that warp's segments, without making it: the delivery cost's term.
double phrase_warp_squared_log_rates(double clip_start_s, double clip_first_s, double clip_last_s,
                                     double clip_end_s, double start_s, double first_s,
                                     double last_s, double end_s);

}  // namespace swh::synth
