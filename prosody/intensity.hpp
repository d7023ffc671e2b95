// Intensity in dB as Praat's `To Intensity` measures it: the squared signal (its local mean
// removed) averaged under a Kaiser window (β = 2π² + 0.5, sidelobes below −190 dB) 6.4 /
// minimum pitch long, whose effective length 3.2 / minimum pitch keeps a periodic sound's
// pitch ripple under 0.00001 dB; in dB re (2·10⁻⁵)², samples taken as pascals.
//
//   IntensityTrack track = track_intensity(samples, 16000);   // every 8 ms
#pragma once

#include <span>

#include "prosody/frame_grid.hpp"

namespace swh::prosody {

struct IntensityOptions {
  double minimum_pitch_hz = 100;
  double time_step_s = 0;  // 0: 0.8 / minimum pitch, as Praat
  bool subtract_mean = true;
};

struct IntensityFrame {
  double time_s = 0;
  double db = 0;  // −300 for digital silence
};

using IntensityTrack = Track<IntensityFrame>;

// Throws swh::Error (invalid_argument) for a non-positive pitch or rate, or a sound shorter
// than one window.
IntensityTrack track_intensity(std::span<const float> samples, int sample_rate,
                               const IntensityOptions& options = {});

}  // namespace swh::prosody
