// espeak-ng mnemonics to CMU phones.
#include "align/pronouncer.hpp"

#include <espeak-ng/speak_lib.h>

#include <map>
#include <mutex>
#include <set>

#include "swh/error.hpp"

namespace swh::align {
namespace {

// espeak-ng's en-us phoneme names (docs/phonemes of espeak-ng; `espeak-ng -x`) and the CMU
// phones closest to each. Rhotic vowels become the vowel and R, syllabic consonants AH + it.
const std::map<std::string, std::vector<std::string>, std::less<>>& table() {
  static const std::map<std::string, std::vector<std::string>, std::less<>> t = {
      {"a", {"AE"}},         {"aa", {"AE"}},        {"a#", {"AH"}},       {"A:", {"AA"}},
      {"A@", {"AA", "R"}},   {"A", {"AA"}},         {"0", {"AA"}},        {"aI", {"AY"}},
      {"aI@", {"AY", "ER"}}, {"aI3", {"AY", "ER"}}, {"aU", {"AW"}},       {"aU@", {"AW", "ER"}},
      {"e", {"EH"}},         {"E", {"EH"}},         {"e@", {"EH", "R"}},  {"E@", {"EH", "R"}},
      {"eI", {"EY"}},        {"@", {"AH"}},         {"@2", {"AH"}},       {"@5", {"AH"}},
      {"@L", {"AH", "L"}},   {"3", {"ER"}},         {"3:", {"ER"}},       {"@r", {"ER"}},
      {"i", {"IY"}},         {"i:", {"IY"}},        {"I", {"IH"}},        {"I2", {"IH"}},
      {"I#", {"IH"}},        {"i@", {"IY", "AH"}},  {"i@3", {"IH", "R"}}, {"I@", {"IH", "R"}},
      {"O", {"AO"}},         {"O2", {"AO"}},        {"O:", {"AO"}},       {"O@", {"AO", "R"}},
      {"o@", {"AO", "R"}},   {"OI", {"OY"}},        {"oU", {"OW"}},       {"oU#", {"OW"}},
      {"o", {"OW"}},         {"U", {"UH"}},         {"u:", {"UW"}},       {"u", {"UW"}},
      {"U@", {"UH", "R"}},   {"V", {"AH"}},         {"p", {"P"}},         {"b", {"B"}},
      {"t", {"T"}},          {"d", {"D"}},          {"k", {"K"}},         {"g", {"G"}},
      {"f", {"F"}},          {"v", {"V"}},          {"T", {"TH"}},        {"D", {"DH"}},
      {"s", {"S"}},          {"z", {"Z"}},          {"S", {"SH"}},        {"Z", {"ZH"}},
      {"h", {"HH"}},         {"tS", {"CH"}},        {"dZ", {"JH"}},       {"m", {"M"}},
      {"n", {"N"}},          {"N", {"NG"}},         {"l", {"L"}},         {"r", {"R"}},
      {"r-", {"R"}},         {"w", {"W"}},          {"j", {"Y"}},         {"?", {"T"}},
      {"t#", {"T"}},         {"*", {"T"}},          {"x", {"K"}},         {"n-", {"AH", "N"}},
      {"m-", {"AH", "M"}},   {"l-", {"AH", "L"}},   {"z#", {"Z"}},        {"W", {"W"}},
      {"C", {"HH"}}};
  return t;
}

std::once_flag initialised;
bool available = false;
std::mutex espeak_lock;  // espeak-ng keeps global state

bool is_stress_mark(char c) {
  return c == '\'' || c == ',' || c == '%' || c == '=';
}

}  // namespace

std::vector<std::string> cmu_phones_of_espeak(std::string_view mnemonic) {
  std::string bare;
  for (char c : mnemonic)
    if (!is_stress_mark(c)) bare += c;
  auto it = table().find(bare);
  return it == table().end() ? std::vector<std::string>{} : it->second;
}

namespace {

// espeak-ng's phonemes of a text, '_' between the phonemes of a word and ' ' between words,
// stress marks before vowels ("w_'eI_t#_I#_d").
std::string espeak_phonemes(std::string_view text) {
  std::call_once(initialised, [] {
    // No audio device: phonemes only. DONT_EXIT: a missing voice is an error, not an exit.
    available =
        espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT) > 0 &&
        (espeak_SetVoiceByName("en-us") == EE_OK || espeak_SetVoiceByName("en") == EE_OK);
  });
  if (!available) {
    throw Error(Errc::unsupported, "espeak-ng could not be initialised for pronunciations", {},
                "install espeak-ng-data (scripts/bootstrap does)");
  }
  std::lock_guard<std::mutex> hold(espeak_lock);
  std::string copy(text);
  const void* cursor = copy.c_str();
  std::string out;
  // Phoneme names separated by '_' (bits 8–23 of the mode), ASCII mnemonics.
  const int mode = ('_' << 8);
  while (cursor) {
    const char* phonemes = espeak_TextToPhonemes(&cursor, espeakCHARS_UTF8, mode);
    if (!phonemes) break;
    if (!out.empty()) out += " ";
    out += phonemes;
  }
  return out;
}

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts;
  std::string piece;
  for (char c : text) {
    if (c == by) {
      if (!piece.empty()) parts.push_back(piece);
      piece.clear();
    } else {
      piece += c;
    }
  }
  if (!piece.empty()) parts.push_back(piece);
  return parts;
}

// Of one word's espeak-ng phonemes, the ordinal among its vowels of the one with primary
// stress, else 0.
int primary_stress(const std::string& word_phonemes) {
  int vowel = 0;
  for (const std::string& phoneme : split(word_phonemes, '_')) {
    std::vector<std::string> cmu = cmu_phones_of_espeak(phoneme);
    if (cmu.empty() || !is_cmu_vowel(cmu.front())) continue;
    if (phoneme.find('\'') != std::string::npos) return vowel;
    ++vowel;
  }
  return 0;
}

}  // namespace

bool is_cmu_vowel(std::string_view phone) {
  static const std::set<std::string, std::less<>> vowels = {
      "AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH", "UW"};
  return vowels.contains(phone.substr(0, 2));
}

int stressed_vowel(std::string_view word) {
  return primary_stress(espeak_phonemes(word));
}

Pronunciation espeak_pronunciation(std::string_view word) {
  Pronunciation out;
  out.espeak = espeak_phonemes(word);
  std::string piece;
  auto flush = [&] {
    if (piece.empty()) return;
    std::vector<std::string> phones = cmu_phones_of_espeak(piece);
    if (phones.empty()) {
      std::string bare;
      for (char c : piece)
        if (!is_stress_mark(c)) bare += c;
      if (!bare.empty()) out.unmapped.push_back(bare);
    }
    for (const std::string& p : phones) out.phones += (out.phones.empty() ? "" : " ") + p;
    piece.clear();
  };
  for (char c : out.espeak) {
    if (c == '_' || c == ' ') {
      flush();
    } else {
      piece += c;
    }
  }
  flush();
  if (out.phones.empty()) {
    ErrorPosition where;
    where.source = std::string(word);
    throw Error(Errc::unsupported,
                "espeak-ng gives no pronunciation for \"" + std::string(word) + "\"", where,
                "spell the word as it is said in the script, or add it to the dictionary");
  }
  return out;
}

}  // namespace swh::align
