// Script-line tokenisation for alignment.
#include "align/script_words.hpp"

#include "core/text.hpp"

namespace swh::align {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

}  // namespace

std::vector<ScriptWord> split_script_words(std::string_view line) {
  std::vector<ScriptWord> words;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && is_space(line[pos])) ++pos;
    std::size_t start = pos;
    while (pos < line.size() && !is_space(line[pos])) ++pos;
    if (pos == start) break;
    std::string_view piece = line.substr(start, pos - start);
    std::string token = spoken_form(piece);
    if (!token.empty()) words.push_back({std::string(piece), std::move(token)});
  }
  return words;
}

}  // namespace swh::align
