// Pitch (f0) by the autocorrelation method of Boersma (1993), "Accurate short-term analysis of
// the fundamental frequency and the harmonics-to-noise ratio of a sampled sound", as Praat's
// `To Pitch (ac)` does it: per frame, the Hanning-windowed autocorrelation divided by the
// window's own (computed with FFTW), its peaks as voiced candidates with an unvoiced candidate
// beside them, and a Viterbi path through the candidates that weighs octave jumps and voicing
// changes. The defaults are Praat's.
//
//   PitchTrack track = track_pitch(samples, 16000);
//   for (const PitchFrame& f : track.frames) f.f0_hz;   // 0 when unvoiced
#pragma once

#include <span>

#include "prosody/frame_grid.hpp"

namespace swh::prosody {

struct PitchOptions {
  double time_step_s = 0;  // 0: 0.75 / floor, as Praat
  double floor_hz = 75;
  double ceiling_hz = 600;
  int max_candidates = 15;
  double silence_threshold = 0.03;
  double voicing_threshold = 0.45;
  double octave_cost = 0.01;
  double octave_jump_cost = 0.35;
  double voiced_unvoiced_cost = 0.14;
  double periods_per_window = 3;  // of the floor's period: 40 ms at 75 Hz
};

struct PitchFrame {
  double time_s = 0;    // the frame's centre, from the first sample's start
  double f0_hz = 0;     // 0 when unvoiced
  double strength = 0;  // the chosen candidate's normalised autocorrelation (0 unvoiced)
};

using PitchTrack = Track<PitchFrame>;

// `samples`: mono at `sample_rate`. Throws swh::Error (invalid_argument) for options Praat
// refuses too (a floor not below the ceiling, a non-positive rate) and a sound shorter than
// one window.
PitchTrack track_pitch(std::span<const float> samples, int sample_rate,
                       const PitchOptions& options = {});

}  // namespace swh::prosody
