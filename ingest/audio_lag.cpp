// GCC-PHAT with FFTW's real transforms.
#include "ingest/audio_lag.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "swh/error.hpp"

namespace swh::ingest {
namespace {

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

// FFTW's plans for one transform size, kept for the next call: sync matches take after take
// at the same few sizes, and planning (twiddle factors) costs as much as the transforms.
// FFTW's planner is not thread-safe, hence the lock; executing a plan on new arrays is. Sizes
// are powers of two, so the cache never holds more than a few dozen.
struct Plans {
  fftw_plan forward = nullptr, inverse = nullptr;
};

class PlanCache {
 public:
  ~PlanCache() {
    for (auto& [size, plans] : cache_) {
      fftw_destroy_plan(plans.forward);
      fftw_destroy_plan(plans.inverse);
    }
  }
  Plans get(std::size_t n) {
    std::lock_guard<std::mutex> hold(lock_);
    Plans& plans = cache_[n];
    if (!plans.forward) {
      std::unique_ptr<double, FftwFree> time(static_cast<double*>(fftw_malloc(sizeof(double) * n)));
      std::unique_ptr<fftw_complex, FftwFree> spectrum(
          static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * (n / 2 + 1))));
      plans.forward =
          fftw_plan_dft_r2c_1d(static_cast<int>(n), time.get(), spectrum.get(), FFTW_ESTIMATE);
      plans.inverse =
          fftw_plan_dft_c2r_1d(static_cast<int>(n), spectrum.get(), time.get(), FFTW_ESTIMATE);
    }
    return plans;
  }

 private:
  std::mutex lock_;
  std::map<std::size_t, Plans> cache_;
};

Plans plans_for(std::size_t n) {
  static PlanCache cache;
  return cache.get(n);
}

std::size_t next_power_of_two(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

}  // namespace

AudioLag estimate_audio_lag(std::span<const float> reference, std::span<const float> other,
                            int sample_rate, double max_lag_s) {
  if (reference.empty() || other.empty() || sample_rate <= 0) {
    throw Error(Errc::invalid_argument,
                "audio lag needs two non-empty signals and a positive sample rate");
  }
  const std::size_t n = next_power_of_two(reference.size() + other.size());
  const std::size_t bins = n / 2 + 1;
  std::unique_ptr<double, FftwFree> time(static_cast<double*>(fftw_malloc(sizeof(double) * n)));
  std::unique_ptr<fftw_complex, FftwFree> a(
      static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins)));
  std::unique_ptr<fftw_complex, FftwFree> b(
      static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins)));
  const Plans plans = plans_for(n);
  auto load = [&](std::span<const float> signal) {
    std::fill(time.get(), time.get() + n, 0.0);
    std::copy(signal.begin(), signal.end(), time.get());
  };
  load(reference);
  fftw_execute_dft_r2c(plans.forward, time.get(), a.get());
  load(other);
  fftw_execute_dft_r2c(plans.forward, time.get(), b.get());
  // The cross-spectrum whitened towards unit magnitude, so that the phase, which carries the
  // delay, decides; bins with next to no energy in either signal are not raised to full
  // weight (a small floor relative to the mean keeps their noise from drowning the peak).
  std::vector<std::complex<double>> cross(bins);
  std::vector<double> magnitude(bins);
  double mean = 0;
  for (std::size_t k = 0; k < bins; ++k) {
    cross[k] = std::complex<double>(a.get()[k][0], a.get()[k][1]) *
               std::conj(std::complex<double>(b.get()[k][0], b.get()[k][1]));
    // sqrt of the norm, not std::abs: hypot's care for overflow costs more than the FFTs here.
    magnitude[k] = std::sqrt(std::norm(cross[k]));
    mean += magnitude[k];
  }
  mean /= static_cast<double>(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double scale = 1.0 / (magnitude[k] + 0.05 * mean + 1e-30);
    a.get()[k][0] = cross[k].real() * scale;
    a.get()[k][1] = cross[k].imag() * scale;
  }
  fftw_execute_dft_c2r(plans.inverse, a.get(), time.get());

  // Lag τ ≥ 0 sits at index τ, negative lags wrap to the end.
  const double* r = time.get();
  const std::ptrdiff_t limit = std::min<std::ptrdiff_t>(
      static_cast<std::ptrdiff_t>(max_lag_s * sample_rate), static_cast<std::ptrdiff_t>(n / 2) - 1);
  auto at = [&](std::ptrdiff_t lag) {
    return r[static_cast<std::size_t>(
        (lag % static_cast<std::ptrdiff_t>(n) + static_cast<std::ptrdiff_t>(n)) %
        static_cast<std::ptrdiff_t>(n))];
  };
  std::ptrdiff_t best = 0;
  for (std::ptrdiff_t lag = -limit; lag <= limit; ++lag) {
    if (at(lag) > at(best)) best = lag;
  }
  // Sub-sample: the vertex of the parabola through the peak and its neighbours.
  double left = at(best - 1), centre = at(best), right = at(best + 1);
  double denominator = left - 2 * centre + right;
  double fraction = std::fabs(denominator) > 1e-18 ? 0.5 * (left - right) / denominator : 0.0;
  // Confidence: the peak against the strongest value at least 5 ms away from it (speech is
  // correlated with itself over a pitch period or so).
  const std::ptrdiff_t guard = std::max<std::ptrdiff_t>(2, sample_rate / 200);
  double runner_up = 1e-12;
  for (std::ptrdiff_t lag = -limit; lag <= limit; ++lag) {
    if (std::llabs(lag - best) > guard) runner_up = std::max(runner_up, at(lag));
  }
  AudioLag result;
  result.lag_s = (static_cast<double>(best) + std::clamp(fraction, -0.5, 0.5)) / sample_rate;
  result.confidence = centre / runner_up;
  return result;
}

}  // namespace swh::ingest
