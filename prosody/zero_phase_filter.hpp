// Zero-phase low-pass filtering of sampled curves (marker speeds, effort, f0 contours): a
// second-order Butterworth run forwards and then backwards, so that peaks keep their times.
// Because the response is applied twice, cutoff_hz is where the combined gain is one half
// (-6 dB) and the roll-off is 24 dB per octave.
#pragma once

#include <span>
#include <vector>

namespace swh::prosody {

// Fills `out` (same size as `in`) with the filtered signal; `in` and `out` may alias.
// Throws swh::Error (invalid_argument) unless 0 < cutoff_hz < sample_rate_hz / 2.
void zero_phase_low_pass(std::span<const double> in, std::span<double> out, double cutoff_hz,
                         double sample_rate_hz);

std::vector<double> zero_phase_low_pass(std::span<const double> in, double cutoff_hz,
                                        double sample_rate_hz);

}  // namespace swh::prosody
