// Glottal epochs through the voiced stretches of a pitch track.
#include "prosody/epochs.hpp"

#include <algorithm>
#include <cmath>

#include "swh/error.hpp"

namespace swh::prosody {
namespace {

struct Stretch {
  std::size_t first = 0, end = 0;      // samples of the clip
  std::span<const PitchFrame> frames;  // its voiced frames, consecutive in the track
};

class EpochFinder {
 public:
  EpochFinder(std::span<const float> x, int rate, double first_sample_s,
              const EpochOptions& options)
      : x_(x), rate_(rate), first_sample_s_(first_sample_s), options_(options) {
    step_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(rate / std::max(1.0, options.coarse_rate))));
    coarse_.resize(x.size() / step_);
    for (std::size_t i = 0; i < coarse_.size(); ++i) {
      float sum = 0;
      for (std::size_t j = 0; j < step_; ++j) sum += x[i * step_ + j];
      coarse_[i] = sum / static_cast<float>(step_);
    }
  }

  // The marks of one stretch, ascending.
  std::vector<std::size_t> marks(const Stretch& s) const {
    // The loudest extremum away from the stretch's ends, where a burst or the next sound may
    // be louder than the voice.
    const auto edge = static_cast<std::size_t>(rate_ / options_.floor_hz);
    const bool long_enough = s.end - s.first > 4 * edge;
    const std::size_t from = long_enough ? s.first + edge : s.first;
    const std::size_t to = long_enough ? s.end - edge : s.end;
    std::size_t loudest = from;
    for (std::size_t i = from; i < to; ++i)
      if (std::abs(x_[i]) > std::abs(x_[loudest])) loudest = i;
    std::vector<std::size_t> before, after;
    for (std::size_t m = loudest; step(s, m, period(s, m), -1, m);) before.push_back(m);
    for (std::size_t m = loudest; step(s, m, period(s, m), +1, m);) after.push_back(m);
    std::vector<std::size_t> all(before.rbegin(), before.rend());
    all.push_back(loudest);
    all.insert(all.end(), after.begin(), after.end());
    return all;
  }

  // The period (samples) at clip sample `at`, from the stretch's f0 interpolated in time.
  double period(const Stretch& s, std::size_t at) const {
    const double t = first_sample_s_ + static_cast<double>(at) / rate_;
    const auto later =
        std::lower_bound(s.frames.begin(), s.frames.end(), t,
                         [](const PitchFrame& f, double time) { return f.time_s < time; });
    double f0;
    if (later == s.frames.begin()) {
      f0 = s.frames.front().f0_hz;
    } else if (later == s.frames.end()) {
      f0 = s.frames.back().f0_hz;
    } else {
      const PitchFrame& b = *later;
      const PitchFrame& a = *(later - 1);
      const double w = (t - a.time_s) / (b.time_s - a.time_s);
      f0 = a.f0_hz + w * (b.f0_hz - a.f0_hz);
    }
    return rate_ / std::max(f0, options_.floor_hz);
  }

 private:
  // From the mark `from`, the next mark a period away in `direction`: false past the stretch.
  // The lag is sought on the coarse signal, then to the sample on the signal itself.
  bool step(const Stretch& s, std::size_t from, double period_samples, int direction,
            std::size_t& next) const {
    const auto coarse_step = static_cast<std::ptrdiff_t>(step_);
    const double coarse_period = period_samples / static_cast<double>(step_);
    const auto coarse = best_lag(coarse_, static_cast<std::ptrdiff_t>(from) / coarse_step,
                                 direction, std::floor((1 - options_.search) * coarse_period),
                                 std::ceil((1 + options_.search) * coarse_period),
                                 std::max(2.0, coarse_period / 2), {0, coarse_.size()});
    // Where the voice fades out (or the track's last frame reaches past it) nothing a period on
    // is like the cycle before.
    if (coarse.lag == 0 || coarse.correlation <= options_.min_correlation) return false;
    const auto near = static_cast<double>(coarse.lag * coarse_step);
    const auto fine = best_lag(
        x_, static_cast<std::ptrdiff_t>(from), direction, near - static_cast<double>(coarse_step),
        near + static_cast<double>(coarse_step), period_samples / 2, {0, x_.size()});
    if (fine.lag == 0) return false;
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(from) + direction * fine.lag;
    if (at < static_cast<std::ptrdiff_t>(s.first) || at >= static_cast<std::ptrdiff_t>(s.end))
      return false;
    next = static_cast<std::size_t>(at);
    return true;
  }

  struct Lag {
    std::ptrdiff_t lag = 0;  // 0: none fits
    double correlation = -2;
  };

  // The lag within [shortest, longest] at which the `half`-wide neighbourhood of `centre` in
  // `x` best correlates with the one `lag` away in `direction`, both within `bounds`.
  static Lag best_lag(std::span<const float> x, std::ptrdiff_t centre, int direction,
                      double shortest, double longest, double half_width,
                      std::pair<std::size_t, std::size_t> bounds) {
    const auto half = static_cast<std::ptrdiff_t>(half_width);
    const auto first = static_cast<std::ptrdiff_t>(bounds.first);
    const auto end = static_cast<std::ptrdiff_t>(bounds.second);
    Lag best;
    if (centre - half < first || centre + half >= end) return best;
    for (auto lag = std::max<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(shortest));
         lag <= static_cast<std::ptrdiff_t>(longest); ++lag) {
      const std::ptrdiff_t other = centre + direction * lag;
      if (other - half < first || other + half >= end) break;
      double cross = 0, energy_a = 0, energy_b = 0;
      for (std::ptrdiff_t j = -half; j <= half; ++j) {
        const double a = x[static_cast<std::size_t>(centre + j)];
        const double b = x[static_cast<std::size_t>(other + j)];
        cross += a * b;
        energy_a += a * a;
        energy_b += b * b;
      }
      const double r = energy_a > 0 && energy_b > 0 ? cross / std::sqrt(energy_a * energy_b) : 0;
      if (r > best.correlation) best = {lag, r};
    }
    return best;
  }

  std::span<const float> x_;
  double rate_;
  double first_sample_s_;
  EpochOptions options_;
  std::size_t step_ = 1;
  std::vector<float> coarse_;
};

}  // namespace

Epochs find_epochs(std::span<const float> samples, int sample_rate, const PitchTrack& pitch,
                   double first_sample_s, const EpochOptions& options) {
  if (sample_rate <= 0 || options.floor_hz <= 0 || options.search <= 0 || options.search >= 0.5) {
    throw Error(Errc::invalid_argument,
                "epochs need a positive rate and floor and a search below 50%", ErrorPosition{},
                "use the default EpochOptions");
  }
  Epochs out;
  // The longest step a mark takes, and a little for rounding.
  out.max_period_s = (1 + options.search + 0.05) / options.floor_hz;
  const EpochFinder finder(samples, sample_rate, first_sample_s, options);
  const auto sample_at = [&](double t) {
    const double s = std::round((t - first_sample_s) * sample_rate);
    return static_cast<std::size_t>(std::clamp(s, 0.0, static_cast<double>(samples.size())));
  };
  const double half_step = pitch.time_step_s / 2;
  for (std::size_t i = 0; i < pitch.frames.size();) {
    if (pitch.frames[i].f0_hz <= 0) {
      ++i;
      continue;
    }
    const std::size_t first_frame = i;
    while (i < pitch.frames.size() && pitch.frames[i].f0_hz > 0) ++i;
    Stretch s;
    s.frames = std::span<const PitchFrame>(pitch.frames).subspan(first_frame, i - first_frame);
    s.first = sample_at(s.frames.front().time_s - half_step);
    s.end = sample_at(s.frames.back().time_s + half_step);
    if (s.end <= s.first) continue;
    const std::vector<std::size_t> marks = finder.marks(s);
    if (marks.size() < 2) continue;
    for (const std::size_t m : marks) {
      // Where two stretches meet, a mark nearer the last than a short period is the same cycle.
      if (!out.samples.empty() &&
          static_cast<double>(m) <
              static_cast<double>(out.samples.back()) + (1 - options.search) * finder.period(s, m))
        continue;
      out.samples.push_back(m);
    }
  }
  return out;
}

}  // namespace swh::prosody
