// A voice whose f0 is known: ten harmonics of a glottal-like source with falling amplitudes.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace swh::testing {

// `seconds` at `rate`, its f0 following `f0(t)` (Hz at t seconds).
template <typename F0>
std::vector<float> harmonic_sound(double seconds, int rate, F0 f0) {
  std::vector<float> out(static_cast<std::size_t>(seconds * rate));
  double phase = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double t = static_cast<double>(i) / rate;
    phase += 2 * std::numbers::pi * f0(t) / rate;
    double x = 0;
    for (int h = 1; h <= 10; ++h) x += std::sin(h * phase) / h;
    out[i] = static_cast<float>(0.3 * x);
  }
  return out;
}

}  // namespace swh::testing
