// Synthetic speech for the capture simulator: a script line spoken by espeak-ng through its C
// API, one intonation phrase after another with a pause at each prosodic break and a pitch
// accent on one word of each phrase, at 48 kHz, with the exact time of every word and phone
// as ground truth, and each accent's time: the f0 peak of its word's stressed vowel.
// Renditions differ in rate, pitch and pause length, drawn from a seed.
//
//   SpeechStyle style = vary_style(seed, rendition);
//   SpeechRendition take = speak_line({{"on", "that", "run"}, {"you", "still", ...}}, style);
//   take.words[3].start_s   // when "you" begins, in seconds from the first sample
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace swh::simulate {

struct SpeechStyle {
  int words_per_minute = 160;
  int pitch = 50;      // espeak-ng's 0–100
  int range = 50;      // pitch range, 0–100
  int break_ms = 350;  // pause at each prosodic break
};

// A style for one rendition of a line, varied around the defaults; the same seed and rendition
// give the same style.
SpeechStyle vary_style(std::uint64_t seed, int rendition);

struct SpokenWord {
  std::string text;
  double start_s = 0, end_s = 0;
  int phrase = 0;
  bool accented = false;
};

struct SpokenPhone {
  std::string phone;  // espeak-ng's phoneme mnemonic
  double start_s = 0, end_s = 0;
  int word = 0;
};

struct SpokenPhrase {
  double start_s = 0, end_s = 0;
  int first_word = 0, word_count = 0;
  int accent_word = 0;    // index into words
  int accent_phone = -1;  // the accented word's stressed vowel, index into phones
  double accent_s = 0;    // the f0 peak of that vowel: the accent's time
};

struct SpeechRendition {
  int sample_rate = 48000;
  std::vector<float> samples;
  std::vector<SpokenWord> words;
  std::vector<SpokenPhone> phones;
  std::vector<SpokenPhrase> phrases;
  SpeechStyle style;
  double duration_s() const { return static_cast<double>(samples.size()) / sample_rate; }
};

// The word of a phrase that carries its accent: the last content word (English puts the
// nuclear accent there by default), else the last word.
int accent_position(const std::vector<std::string>& phrase);

// Speaks the phrases in order, in a child process forked for the line: call it where no other
// thread of the process is allocating (a fork copies an allocator lock another thread holds;
// glibc's malloc guards against that, AddressSanitizer's does not). Recorders in tests are
// `swh simulate` processes for that reason. Throws swh::Error (unsupported) when espeak-ng or its
// English voice is missing, (invalid_argument) when there are no words.
SpeechRendition speak_line(const std::vector<std::vector<std::string>>& phrases,
                           const SpeechStyle& style);

}  // namespace swh::simulate
