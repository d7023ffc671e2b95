// Forced alignment of speech to its text with pocketsphinx (Debian's pocketsphinx 5prealpha,
// the en-us acoustic model and CMU dictionary): the words as a finite-state grammar with an
// optional pause between any two, alternate pronunciations, `-remove_silence no` (its voice
// activity detection drops frames and shifts every time), the audio resampled to 16 kHz by
// soxr. Phone times come from a second pass over the chosen pronunciations with one phone per
// "word". A free phone-loop decode of the same audio gives the score the best phones would
// have: how far the forced score falls below it tells speech that is not the text. Words the
// dictionary lacks are pronounced by espeak-ng and reported. A long take is cut at pauses and
// aligned piece by piece, so that a misreading or a lost path stays in its piece.
//
//   Aligner aligner;                       // loads the model once (about half a second)
//   Alignment a = aligner.align(samples, 48000, {"she", "had", "your", "dark", "suit"});
//   a.words[1].start_s                     // seconds from the first sample
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace swh::align {

// Written into every stored alignment, so that results of another aligner are told apart.
inline constexpr const char* kAlignerVersion =
    "swh-align 1 (pocketsphinx 5prealpha, en-us, soxr HQ)";

struct AlignerModel {
  std::string acoustic_model = "/usr/share/pocketsphinx/model/en-us/en-us";
  std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
};

struct AlignOptions {
  double pause_probability = 0.1;  // of a pause between two words
  bool phones = true;              // the phone pass
  bool check = true;               // the free phone-loop pass (mismatch and suspect words)
  // Word edges next to a pause moved below the 10 ms frame, to where the level crosses
  // halfway between pause and word (±30 ms): on the simulated kitchen session 58% → 72% of
  // boundaries within 25 ms, median 19 → 13 ms; on TIMIT sa1 59% → 64% within 10 ms.
  bool refine = true;
  // Mean shortfall of the forced score below the free loop's, per 10 ms frame in pocketsphinx
  // log units (1.0001 base, >> 10), above which the speech is taken not to be the text: read
  // speech that matches falls 5–15 below, a wrong line 40 and more.
  double suspect_mismatch = 25;
  // A word whose own mismatch exceeds the take's median word by more than this is taken to be
  // misread (a substituted word in read speech scores 70–80 above, a correct one under 25;
  // espeak-ng's synthetic voice spreads up to 60).
  double suspect_word_excess = 60;
  // Takes at least twice this long are cut at pauses into pieces of at least this length and
  // aligned piece by piece.
  double piece_s = 15;
};

struct AlignedPhone {
  std::string phone;  // CMU phone
  double start_s = 0, end_s = 0;
};

struct AlignedWord {
  std::string token;          // as given
  std::string variant;        // the dictionary entry the decoder chose: "was(2)"
  std::string pronunciation;  // its CMU phones
  double start_s = 0, end_s = 0;
  double mismatch = 0;  // as Alignment::mismatch, over this word's frames
  std::vector<AlignedPhone> phones;
};

// A place where the speech is not the text (found by align/viterbi_aligner.hpp).
struct Misread {
  enum class Kind { substituted, inserted, deleted };
  Kind kind = Kind::substituted;
  // The text's word said otherwise (substituted) or not said (deleted); for speech the text
  // lacks, the word it came before (the number of words: after the last).
  std::size_t word = 0;
  double start_s = 0, end_s = 0;  // the speech in question (deleted: where the word would be)
  std::string heard;              // the phones a free loop hears there ("" for a deleted word)
};

const char* misread_kind_name(Misread::Kind kind);  // "substituted", "inserted", "deleted"

struct Alignment {
  std::vector<AlignedWord> words;
  double duration_s = 0;
  int frames = 0;
  double score = 0;       // forced acoustic score per frame
  double loop_score = 0;  // free phone-loop score per frame
  double mismatch = 0;    // loop_score − score: ≥ 0, small when the speech is the text
  bool suspect = false;   // mismatch above AlignOptions::suspect_mismatch, or a word misread
  std::vector<std::size_t> suspect_words;  // indexes of the words most likely wrong, worst first
  std::vector<Misread> misreads;           // in the order they were said
  std::vector<std::string> generated;      // "word: PH ON ES" pronounced by espeak-ng
  std::vector<double> cuts_s;  // where a long take was cut into pieces; empty: aligned whole
};

class Aligner {
 public:
  // Throws swh::Error (not_found: the model; unsupported: pocketsphinx refused it).
  explicit Aligner(const AlignerModel& model = {});
  ~Aligner();
  Aligner(const Aligner&) = delete;
  Aligner& operator=(const Aligner&) = delete;

  // `samples`: mono at `sample_rate`; `words`: lower-case tokens (align/normalise.hpp spells
  // out numbers). Throws swh::Error (invalid_argument: no words or no audio; format_error: the
  // speech could not be fitted to the words at all).
  Alignment align(std::span<const float> samples, int sample_rate,
                  const std::vector<std::string>& words, const AlignOptions& options = {});

  // The forced score per frame of each candidate text over the audio, without phones or
  // checks: for choosing which script line a take holds. Lower (more negative) fits worse;
  // nullopt when a text cannot be fitted at all. The audio is evaluated once for all of them.
  std::vector<std::optional<double>> fit(std::span<const float> samples, int sample_rate,
                                         const std::vector<std::vector<std::string>>& candidates);

  // The pronunciation the dictionary (or espeak-ng, then added) gives a word.
  std::string pronunciation(const std::string& word);

 private:
  struct Decoder;
  struct Decode;
  enum class DecoderKind { fast, careful, phones, replay };
  // Made on first need.
  Decoder& decoder(DecoderKind kind);
  // The word pass, by the `first` decoder or, when it cannot fit the words, the careful one;
  // returns the decoder that ran it (its dictionary holds the words' pronunciations).
  Decoder& word_pass(std::span<const std::int16_t> audio, const std::vector<std::string>& words,
                     double pause_probability, Decode& pass, DecoderKind first);
  // Every pass over one stretch of audio that is aligned as a whole.
  Alignment align_piece(std::span<const std::int16_t> audio, const std::vector<std::string>& words,
                        const AlignOptions& options);
  std::unique_ptr<Decoder> make_decoder(DecoderKind kind) const;
  AlignerModel model_;
  // fast: the word pass, every senone scored and written down; careful: wider beams for what
  // the fast one cannot fit; phones: scores only what it searches (a long take's first pass);
  // replay: the phone pass and the free loop over the scores the word pass wrote, so that the
  // loop's score compares with the word pass's and no Gaussian is evaluated twice.
  std::unique_ptr<Decoder> decoders_[4];
  std::filesystem::path scores_dir_;  // the decoders' senone scores, removed with the aligner
};

// Mono audio at any rate to 16 kHz (soxr, high quality, linear phase: no delay).
std::vector<float> resample_to_16k(std::span<const float> samples, int sample_rate);

// 16-bit samples with triangular dither of one step, from a fixed seed so that an alignment
// repeats exactly: stretches of digital silence (exact zeros, as synthetic or gated audio has)
// give the cepstra an energy no speech has, and pocketsphinx's FSG search then loses its final
// state.
std::vector<std::int16_t> dithered_pcm16(std::span<const float> samples);

// Word edges next to a pause (`after_pause[i]`: word i's start; `before_pause[i]`: its end)
// moved, within ±30 ms, to where the level of the 16 kHz `audio` (5 ms windows every 1 ms)
// crosses halfway in dB between the pause and the word, when the two differ by 10 dB or more.
void refine_pause_edges(std::span<const std::int16_t> audio, Alignment& alignment,
                        const std::vector<bool>& after_pause,
                        const std::vector<bool>& before_pause);

}  // namespace swh::align
