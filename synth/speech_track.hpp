// The speech of an utterance (paper, section 3.3.2): the chosen sound units spliced phrase
// after phrase at their quietest points between the phrases, with short crossfades, their
// loudness matched and their pitch moved by TD-PSOLA (synth/psola.hpp) so that each join's
// pitch error is corrected, spread over the sentence. The speech is the utterance's rigid time
// line: where each phrase, word and pitch peak lands in it is what the motion is warped to.
//
//   SpeechTrack speech = splice_speech(file, library, plan, {});
//   speech.samples, speech.phrases[1].first_peak_s
#pragma once

#include <vector>

#include "synth/plan.hpp"
#include "synth/unit_library.hpp"
#include "unitdb/unit_database.hpp"

namespace swh::synth {

struct SpliceOptions {
  double crossfade_s = 0.01;
  double quiet_window_s = 0.01;  // the span whose energy is least where two phrases are joined
  double max_gain_db = 6;        // loudness matching never changes a phrase by more
  bool adjust_pitch = true;
  double max_pitch_shift_semitones = 4;  // beyond it PSOLA is heard: all shifts scaled down
};

struct SpokenPhrase {
  // On the utterance's clock (seconds from its first sample).
  double start_s = 0, end_s = 0;               // of the phrase's words
  double first_peak_s = 0, last_peak_s = 0;    // its playback window
  double join_before_s = 0, join_after_s = 0;  // where its audio begins and ends in the output
  std::vector<unitdb::UnitWord> words;
  std::vector<double> peaks_s;
  double gain_db = 0;
  double pitch_factor = 1;  // its voice's new f0 over the recording's
};

struct SpeechTrack {
  int sample_rate = 0;
  std::vector<float> samples;
  std::vector<SpokenPhrase> phrases;
  double duration_s() const { return static_cast<double>(samples.size()) / sample_rate; }
};

// Per phrase of the plan, the factor its voice is moved by. Each join between phrases i and
// i + 1 asks that log f[i+1] - log f[i] = -log join_pitch_ratio; those are met exactly and the
// log factors centred on zero (the least-squares solution that keeps the sentence's register),
// so the correction is spread evenly over the sentence instead of piling up towards its end.
// When a factor would pass `max_shift_semitones` either way, all are scaled down together.
std::vector<double> pitch_factors(const UnitLibrary& library, const UtterancePlan& plan,
                                  double max_shift_semitones);

// Silence before and after the speech, every time in it moved along.
void add_silence(SpeechTrack& speech, double before_s, double after_s);

// Throws swh::Error (unsupported) when the chosen sounds were recorded at different rates.
SpeechTrack splice_speech(unitdb::UnitDatabase& file, const UnitLibrary& library,
                          const UtterancePlan& plan, const SpliceOptions& options);

}  // namespace swh::synth
