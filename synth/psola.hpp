// The voice raised or lowered at the same duration by time-domain pitch-synchronous
// overlap-add (TD-PSOLA; Moulines & Charpentier 1990, "Pitch-synchronous waveform processing
// techniques for text-to-speech synthesis using diphones"). Around each glottal epoch of the
// recording a grain is cut with a raised-cosine window; in voiced stretches the grains are laid
// down again a period / factor apart, each taken from the epoch nearest its new place in
// time, so the duration stays and the spectral envelope (the words) goes along. Unvoiced
// sound is copied as it is.
//
// Each grain's window reaches to its neighbours' places, so the windows sum to one wherever
// grains are no farther apart than the recording's periods: a factor of one gives the sound
// back unchanged, and raising the voice neither swells nor thins it. Lowering it spreads the
// grains beyond a period apart; their windows never reach past the recording's own periods
// (that would copy the next cycle's start twice), so the voice decays between them as a
// lower voice does.
//
//   std::vector<float> higher = shift_pitch(samples, epochs, 0.0167 * 48000, 1.06);
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace swh::synth {

// `epochs`: ascending sample positions in `samples` (unitdb::UnitDatabase::sound_epochs);
// consecutive ones farther apart than `max_period_samples` lie in different voiced stretches,
// and a stretch of one epoch is unvoiced. `factor`: the new f0 over the old. Throws
// swh::Error (invalid_argument) for a factor that is not positive or epochs out of order or
// outside the samples.
std::vector<float> shift_pitch(std::span<const float> samples, std::span<const std::int32_t> epochs,
                               double max_period_samples, double factor);

}  // namespace swh::synth
