// What the performer says for a written token, as the words the pronouncing dictionary holds:
// numbers, ordinals, years, money, percentages and common abbreviations spelled out.
// Punctuation is already gone (script_words); a hyphenated compound the dictionary lacks is
// pronounced by the aligner as its parts.
//
//   spoken_words("21")     -> {"twenty", "one"}
//   spoken_words("1999")   -> {"nineteen", "ninety", "nine"}
//   spoken_words("3rd")    -> {"third"}
//   spoken_words("dr")     -> {"doctor"}
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace swh::align {

// `token` is lower case without outer punctuation (ScriptWord::token). Words that need no
// expansion come back as themselves.
std::vector<std::string> spoken_words(std::string_view token);

// The words of a text as the aligner takes them, each tied to the written word it came from
// (split_script_words): "Room 21." -> room (Room), twenty (21.), one (21.).
struct AlignedToken {
  std::string token;     // lower case, in the dictionary's spelling
  std::string display;   // the written word it comes from
  std::size_t word = 0;  // index of that written word
};
std::vector<AlignedToken> alignment_tokens(std::string_view text);

// A non-negative integer in words ("one hundred and five" without "and": "one hundred five").
std::vector<std::string> number_words(unsigned long long n);

}  // namespace swh::align
