// Glottal epochs (pitch marks): one instant in each period of the voice, through the voiced
// stretches of a pitch track — where TD-PSOLA (synth/psola.hpp) centres its grains. As Praat's
// `To PointProcess (periodic, cc)` places them: each stretch starts from its loudest extremum,
// and every next mark, about a period on (the track's f0 there), is where the period-long
// waveform around it best correlates with the one around the mark before — so the marks keep
// the first one's phase of the cycle. (Moving each mark to its nearest waveform peak instead
// makes them jump between the peaks of a low voice's cycle: a PSOLA built on such marks is
// heard, and measured, as jitter.)
//
//   PitchTrack pitch = track_pitch(samples, 48000);
//   Epochs e = find_epochs(samples, 48000, pitch);
//   e.samples;   // ascending; a gap wider than e.max_period_s separates voiced stretches
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "prosody/pitch.hpp"

namespace swh::prosody {

struct EpochOptions {
  double floor_hz = 75;        // the pitch track's floor: no period is longer
  double search = 0.2;         // the next mark is sought within ±20% of the period
  double coarse_rate = 12000;  // the correlation is computed at about this rate
  // A stretch ends where the next period correlates no better (silence, or noise): low voices
  // change shape from cycle to cycle, so a higher bar would cut them off where Praat goes on.
  double min_correlation = 0;
};

struct Epochs {
  std::vector<std::size_t> samples;  // ascending
  // Consecutive marks farther apart than this lie in different voiced stretches; nearer
  // stretches are one (what separates them is shorter than a period).
  double max_period_s = 0;
};

// `samples[0]` lies at `first_sample_s` on the pitch track's clock (a clip of the recording
// the track was made from). A stretch of fewer than two periods gets no marks.
Epochs find_epochs(std::span<const float> samples, int sample_rate, const PitchTrack& pitch,
                   double first_sample_s = 0, const EpochOptions& options = {});

}  // namespace swh::prosody
