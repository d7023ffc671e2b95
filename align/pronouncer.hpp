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

// Which of a word's vowels carries its primary stress, as espeak-ng says the word (ordinal
// among its vowels; 0 when it marks none): "waited" 0, "potato" 1, "remember" 1. Stress in a
// word said alone, not in its phrase: an emphasised function word is accented where its
// stress would be. Throws as espeak_pronunciation does.
int stressed_vowel(std::string_view word);

}  // namespace swh::align
