// The frames of a short-term analysis as Praat places them (its Sampled_shortTermAnalysis):
// as many windows as fit, every step, centred symmetrically in the sound; and a track of
// per-frame values on such a grid.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace swh::prosody {

struct FrameGrid {
  std::size_t count = 0;
  double first_s = 0, step_s = 0;  // centre of the first frame, from the first sample's start
  double time(std::size_t frame) const { return first_s + static_cast<double>(frame) * step_s; }
};

// Throws swh::Error (invalid_argument) naming `analysis` when the sound is shorter than one
// window.
FrameGrid frame_grid(std::size_t samples, int sample_rate, double window_s, double step_s,
                     const std::string& analysis);

template <typename Frame>
struct Track {
  double time_step_s = 0;
  std::vector<Frame> frames;
};

}  // namespace swh::prosody
