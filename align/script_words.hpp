// The words of a script line as the performer reads them (for display) and as the aligner
// looks them up in the pronouncing dictionary (lower case, outer punctuation stripped).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swh::align {

struct ScriptWord {
  std::string display;  // as written in the grammar: "Ow,"  "dude!"  "don't"
  std::string token;    // for alignment: "ow"  "dude"  "don't"
};

// Splits at white space; each token is the piece's spoken_form() (core/text.hpp). Pieces with
// nothing left to say ("—", "...") are not words and are dropped.
std::vector<ScriptWord> split_script_words(std::string_view line);

}  // namespace swh::align
