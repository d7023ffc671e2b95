// Forward-backward Butterworth biquad with odd-reflection padding and steady-state start.
#include "prosody/zero_phase_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "swh/error.hpp"

namespace swh::prosody {
namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;  // a0 normalised to 1
};

// Bilinear transform of the analogue Butterworth prototype with the cutoff prewarped.
Biquad butterworth_low_pass(double cutoff_hz, double sample_rate_hz) {
  double k = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  double q = std::numbers::sqrt2;  // 1/Q of a Butterworth pair
  double norm = 1.0 / (1.0 + q * k + k * k);
  Biquad f;
  f.b0 = k * k * norm;
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2.0 * (k * k - 1.0) * norm;
  f.a2 = (1.0 - q * k + k * k) * norm;
  return f;
}

// One pass (transposed direct form II), started in the steady state of a constant input equal
// to the first sample, so that the padded edge does not ring.
void run(const Biquad& f, std::vector<double>& x) {
  if (x.empty()) return;
  double z2 = (f.b2 - f.a2) * x.front();
  double z1 = (f.b1 - f.a1) * x.front() + z2;
  for (double& sample : x) {
    double input = sample;
    double output = f.b0 * input + z1;
    z1 = f.b1 * input - f.a1 * output + z2;
    z2 = f.b2 * input - f.a2 * output;
    sample = output;
  }
}

}  // namespace

void zero_phase_low_pass(std::span<const double> in, std::span<double> out, double cutoff_hz,
                         double sample_rate_hz) {
  if (!(sample_rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < sample_rate_hz / 2)) {
    throw Error(Errc::invalid_argument,
                "low-pass cutoff " + std::to_string(cutoff_hz) + " Hz must lie between 0 and " +
                    "half the sample rate " + std::to_string(sample_rate_hz) + " Hz");
  }
  if (out.size() != in.size()) {
    throw Error(Errc::invalid_argument, "filter output holds " + std::to_string(out.size()) +
                                            " samples for an input of " +
                                            std::to_string(in.size()));
  }
  std::size_t n = in.size();
  if (n < 2) {
    std::copy(in.begin(), in.end(), out.begin());
    return;
  }
  // Odd reflection about each end (2·x0 − x[i]) keeps slope continuous across the edge.
  std::size_t pad =
      std::min(n - 1, static_cast<std::size_t>(std::ceil(2.0 * sample_rate_hz / cutoff_hz)) + 9);
  std::vector<double> x(n + 2 * pad);
  for (std::size_t i = 0; i < pad; ++i) x[i] = 2.0 * in[0] - in[pad - i];
  std::copy(in.begin(), in.end(), x.begin() + static_cast<std::ptrdiff_t>(pad));
  for (std::size_t i = 0; i < pad; ++i) x[pad + n + i] = 2.0 * in[n - 1] - in[n - 2 - i];

  Biquad f = butterworth_low_pass(cutoff_hz, sample_rate_hz);
  run(f, x);
  std::reverse(x.begin(), x.end());
  run(f, x);
  std::reverse(x.begin(), x.end());
  std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(pad), n, out.begin());
}

std::vector<double> zero_phase_low_pass(std::span<const double> in, double cutoff_hz,
                                        double sample_rate_hz) {
  std::vector<double> out(in.size());
  zero_phase_low_pass(in, out, cutoff_hz, sample_rate_hz);
  return out;
}

}  // namespace swh::prosody
