// Praat's frame placement, with its arithmetic.
#include "prosody/frame_grid.hpp"

#include <cmath>

#include "swh/error.hpp"

namespace swh::prosody {

FrameGrid frame_grid(std::size_t samples, int sample_rate, double window_s, double step_s,
                     const std::string& analysis) {
  // Samples times the sample period, as Praat reckons the duration, so that the count rounds
  // as its does (795 frames of a 7.99 s sound at 48 kHz, not 796).
  const double duration = static_cast<double>(samples) * (1.0 / sample_rate);
  if (duration < window_s) {
    throw Error(Errc::invalid_argument,
                "the sound (" + std::to_string(duration) + " s) is shorter than one " + analysis +
                    " window (" + std::to_string(window_s) + " s)",
                {}, "analyse a longer sound, or shorten the window (a higher floor)");
  }
  FrameGrid g;
  g.step_s = step_s;
  g.count = static_cast<std::size_t>(std::floor((duration - window_s) / step_s)) + 1;
  g.first_s = 0.5 * duration - 0.5 * static_cast<double>(g.count) * step_s + 0.5 * step_s;
  return g;
}

}  // namespace swh::prosody
