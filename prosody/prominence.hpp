// Pitch-accent proposals for analysts: in each intonation phrase of an aligned take, every
// syllable nucleus (vowel) whose pitch peaks or rises is a candidate accent, scored by how far
// its f0 stands above the phrase's declination line, how much it rose into the peak, its
// loudness, its length against the phrase's other vowels, whether it is the stressed vowel
// of its word, and where it falls in the phrase: the accent a listener hears as the phrase's
// emphasis is its nuclear accent, the last one (Ladd, Intonational Phonology, 2008), so of
// two equally prominent syllables the later ranks first. The phrase's first and last
// candidates are always kept, marked as landmarks: the synthesis bounds a phrase's playback
// window by them.
//
//   std::vector<PhraseProminence> p = propose_prominence(pitch, intensity, phrases);
//   p[0].accents[0].time_s   // the phrase's most likely accent
#pragma once

#include <cstddef>
#include <vector>

#include "prosody/intensity.hpp"
#include "prosody/pitch.hpp"

namespace swh::prosody {

// A vowel of an aligned word, in seconds on the pitch track's clock, and the end of its
// syllable (the next vowel of the word, else the word's end): a syllable's f0 can peak in its
// voiced coda ("long").
struct Nucleus {
  double start_s = 0, end_s = 0;
  double syllable_end_s = 0;
  std::size_t word = 0;   // the word's position in the take, reported with the candidate
  bool stressed = false;  // its word's lexically stressed vowel
};

struct PhraseNuclei {
  double start_s = 0, end_s = 0;
  std::vector<Nucleus> nuclei;  // in time order
};

struct ProminenceOptions {
  double search_s = 0.25;      // how far before a peak its rise is looked for
  double rise_reach_s = 0.15;  // how far past its syllable a rise may run on to its top
  double min_score = 0.25;     // weaker candidates are dropped, unless landmarks
  double unstressed = 0.6;     // the score of an unstressed vowel's candidate is scaled by this
  // The share of the score that rises with the candidate's position in the phrase, from its
  // start (none) to its end (all).
  double nuclear = 0.15;
  // How the parts of a candidate's score are weighed (they sum to 1). Loudness leads: of
  // the cues the score reads, it best tells the emphasised word in simulated sessions of two
  // grammars (docs/prosody.md has the figures); refit them on analysts' confirmations.
  struct Weights {
    double height = 0.25, rise = 0.1, loudness = 0.45, length = 0.2;
  } weights;
};

struct AccentCandidate {
  enum class Shape { peak, rise };  // f0 falls after it, or keeps rising past the vowel
  double time_s = 0;
  double f0_hz = 0;
  double score = 0;  // 0–1
  std::size_t word = 0;
  Shape shape = Shape::peak;
  bool first = false, last = false;  // the phrase's first or last candidate: landmarks
  bool stressed = false;             // on its word's stressed vowel
  // The parts of the score, each 0–1, for analysts who ask why.
  double height = 0, rise = 0, loudness = 0, length = 0, position = 0;
};

struct PhraseProminence {
  std::vector<AccentCandidate> accents;  // best first
};

// One result per phrase, in order. A phrase with no voiced vowel has no candidates.
std::vector<PhraseProminence> propose_prominence(const PitchTrack& pitch,
                                                 const IntensityTrack& intensity,
                                                 const std::vector<PhraseNuclei>& phrases,
                                                 const ProminenceOptions& options = {});

}  // namespace swh::prosody
