// Pronunciations for words the CMU dictionary lacks, from espeak-ng's letter-to-sound rules:
// its phoneme mnemonics for US English mapped to the CMU (ARPAbet) phone set that the acoustic
// model knows. espeak-ng is initialised once per process, on first use.
//
//   espeak_pronunciation("blorptastic")  ->  "B L AO R P T EY S T IH K"
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swh::align {

struct Pronunciation {
  std::string phones;                 // CMU phones separated by spaces, no stress marks
  std::string espeak;                 // espeak-ng's own mnemonics, for the report
  std::vector<std::string> unmapped;  // espeak phonemes with no CMU counterpart (dropped)
};

// Throws swh::Error (unsupported) when espeak-ng cannot be initialised or gives no phonemes.
Pronunciation espeak_pronunciation(std::string_view word);

// One espeak-ng mnemonic (stress marks removed) as CMU phones: "aI" -> {"AY"}, "A@" -> {"AA",
// "R"}; empty when there is none.
std::vector<std::string> cmu_phones_of_espeak(std::string_view mnemonic);

// Whether a CMU phone (with or without its stress digit) is a vowel.
bool is_cmu_vowel(std::string_view phone);

// For each word of a phrase, which of its vowels carries primary stress as espeak-ng says the
// phrase (ordinal among the word's vowels), or -1 when the word is unstressed there, as
// function words usually are: {"you", "waited", "too", "long"} -> {-1, 0, 0, 0}. Throws as
// espeak_pronunciation does.
std::vector<int> stressed_vowels(const std::vector<std::string>& words);

}  // namespace swh::align
