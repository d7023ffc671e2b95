// Where one recording of a sound lies inside another: the lag between a camcorder's own audio
// and the audio recorder, by generalised cross-correlation with phase transform (GCC-PHAT,
// Knapp & Carter 1976) computed with FFTW, refined below a sample by a parabola through the
// peak. Sync uses it to place a camera on the recorder's timeline to well under a millisecond.
#pragma once

#include <span>

namespace swh::ingest {

struct AudioLag {
  double lag_s = 0;  // `other`'s first sample lies this far into `reference` (negative: before it)
  double confidence = 0;  // the peak over the largest value away from it: > 3 is a clear match
};

// Both signals at `sample_rate`; lags beyond ±max_lag_s are not considered. Throws swh::Error
// (invalid_argument) for empty signals or a non-positive rate.
AudioLag estimate_audio_lag(std::span<const float> reference, std::span<const float> other,
                            int sample_rate, double max_lag_s);

}  // namespace swh::ingest
