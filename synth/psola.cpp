// TD-PSOLA.
#include "synth/psola.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "swh/error.hpp"

namespace swh::synth {
namespace {

struct Grain {
  std::int64_t at = 0;    // centre in the output
  std::int64_t from = 0;  // centre in the recording
  bool voiced = false;
  // The recording's periods either side of `from`: a voiced grain's window reaches no farther.
  std::int64_t left_period = 0, right_period = 0;
};

// The time of phase `u` of a voiced stretch, whose epochs lie at phases 0, 1, 2, ...: a
// monotone cubic (Fritsch & Carlson) through the epochs. Laying new grains at phases 1 / factor
// apart follows the voice's period as it changes smoothly across cycles — a period taken from
// the single interval a grain falls in made a changing voice's new f0 lag and step — and at a
// factor of one gives back the epochs themselves.
class StretchPhase {
 public:
  explicit StretchPhase(std::span<const std::int32_t> epochs) : epochs_(epochs) {}
  double last() const { return static_cast<double>(epochs_.size() - 1); }
  double time(double u) const {
    const std::size_t j = std::min(static_cast<std::size_t>(u), epochs_.size() - 2);
    const double f = u - static_cast<double>(j);
    if (f == 0) return at(j);
    const double f2 = f * f, f3 = f2 * f;
    return (2 * f3 - 3 * f2 + 1) * at(j) + (f3 - 2 * f2 + f) * slope(j) +
           (-2 * f3 + 3 * f2) * at(j + 1) + (f3 - f2) * slope(j + 1);
  }

 private:
  double at(std::size_t i) const { return static_cast<double>(epochs_[i]); }
  double interval(std::size_t i) const { return at(i + 1) - at(i); }
  // Samples per cycle at epoch i: the mean of the intervals beside it, kept within three times
  // the smaller so that the curve never turns back.
  double slope(std::size_t i) const {
    if (i == 0) return interval(0);
    if (i + 1 == epochs_.size()) return interval(i - 1);
    return std::min((interval(i - 1) + interval(i)) / 2,
                    3 * std::min(interval(i - 1), interval(i)));
  }
  std::span<const std::int32_t> epochs_;
};

// Where the grains go: unvoiced ones where they were (the ends, and a period outside each
// voiced stretch, so the windows there are the recording's), voiced ones 1 / factor cycles
// apart through each stretch, each from the epoch nearest in phase.
std::vector<Grain> lay_grains(std::span<const std::int32_t> epochs, std::int64_t n,
                              double max_period, double factor) {
  std::vector<Grain> grains{{0, 0, false, 0, 0}};
  const auto unvoiced_at = [&](std::int64_t at) {
    if (at > grains.back().at && at < n - 1) grains.push_back({at, at, false, 0, 0});
  };
  for (std::size_t b = 0; b < epochs.size();) {
    std::size_t e = b + 1;
    while (e < epochs.size() && epochs[e] - epochs[e - 1] <= max_period) ++e;
    if (e - b < 2) {
      b = e;
      continue;
    }
    const auto epoch = [&](std::size_t i) { return static_cast<std::int64_t>(epochs[i]); };
    const std::int64_t first_period = epoch(b + 1) - epoch(b);
    const std::int64_t last_period = epoch(e - 1) - epoch(e - 2);
    unvoiced_at(epoch(b) - first_period);
    const StretchPhase phase(epochs.subspan(b, e - b));
    for (std::size_t k = 0;; ++k) {
      const double u = static_cast<double>(k) / factor;
      if (u > phase.last()) break;
      const std::size_t nearest = b + static_cast<std::size_t>(std::lround(u));
      const auto at = std::llround(phase.time(u));
      if (at > grains.back().at) {
        grains.push_back({at, epoch(nearest), true,
                          nearest > b ? epoch(nearest) - epoch(nearest - 1) : first_period,
                          nearest + 1 < e ? epoch(nearest + 1) - epoch(nearest) : last_period});
      }
    }
    unvoiced_at(epoch(e - 1) + last_period);
    b = e;
  }
  if (n - 1 > grains.back().at) grains.push_back({n - 1, n - 1, false, 0, 0});
  return grains;
}

// Adds `x` around `from`, weighted by a raised cosine falling over `length` samples on the
// side of `direction`, into `y` around `at`.
void add_half(std::span<const float> x, std::vector<float>& y, std::int64_t at, std::int64_t from,
              std::int64_t length, int direction) {
  const double step = std::numbers::pi / static_cast<double>(std::max<std::int64_t>(length, 1));
  const double cos_step = std::cos(step), sin_step = std::sin(step);
  double c = cos_step, s = sin_step;  // cos and sin of π d / length, from d = 1
  const auto n = static_cast<std::int64_t>(x.size());
  for (std::int64_t d = 1; d < length; ++d) {
    const std::int64_t o = at + direction * d, source = from + direction * d;
    if (o >= 0 && o < n && source >= 0 && source < n) {
      y[static_cast<std::size_t>(o)] +=
          static_cast<float>(0.5 * (1 + c)) * x[static_cast<std::size_t>(source)];
    }
    const double next_c = c * cos_step - s * sin_step;
    s = s * cos_step + c * sin_step;
    c = next_c;
  }
}

}  // namespace

std::vector<float> shift_pitch(std::span<const float> samples, std::span<const std::int32_t> epochs,
                               double max_period_samples, double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) {
    throw Error(Errc::invalid_argument,
                "a pitch factor must be positive, not " + std::to_string(factor), {},
                "give the new f0 over the old");
  }
  const auto n = static_cast<std::int64_t>(samples.size());
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    if (epochs[i] < 0 || epochs[i] >= n || (i > 0 && epochs[i] <= epochs[i - 1])) {
      throw Error(Errc::invalid_argument,
                  "epoch " + std::to_string(i) + " (sample " + std::to_string(epochs[i]) +
                      ") is out of order or outside the " + std::to_string(n) + " samples",
                  {}, "give the epochs stored with the sound unit");
    }
  }
  std::vector<float> y(samples.size(), 0.0f);
  if (n == 0) return y;
  const std::vector<Grain> grains = lay_grains(epochs, n, max_period_samples, factor);
  for (std::size_t k = 0; k < grains.size(); ++k) {
    const Grain& g = grains[k];
    std::int64_t left = k > 0 ? g.at - grains[k - 1].at : 0;
    std::int64_t right = k + 1 < grains.size() ? grains[k + 1].at - g.at : 0;
    if (g.voiced && k > 0 && grains[k - 1].voiced) left = std::min(left, g.left_period);
    if (g.voiced && k + 1 < grains.size() && grains[k + 1].voiced)
      right = std::min(right, g.right_period);
    y[static_cast<std::size_t>(g.at)] += samples[static_cast<std::size_t>(g.from)];
    add_half(samples, y, g.at, g.from, left, -1);
    add_half(samples, y, g.at, g.from, right, +1);
  }
  return y;
}

}  // namespace swh::synth
