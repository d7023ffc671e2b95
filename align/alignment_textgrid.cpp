#include "align/alignment_textgrid.hpp"

namespace swh::align {

formats::TextGrid alignment_textgrid(const Alignment& alignment,
                                     const std::vector<AlignedToken>& tokens) {
  formats::TextGrid grid;
  grid.end_s = alignment.duration_s;
  formats::TextGridTier words{"words", false, {}, {}}, phones{"phones", false, {}, {}};
  for (std::size_t i = 0; i < alignment.words.size(); ++i) {
    const AlignedWord& w = alignment.words[i];
    const bool continues = i > 0 && i < tokens.size() && tokens[i].word == tokens[i - 1].word &&
                           !words.intervals.empty();
    if (continues) {
      words.intervals.back().end_s = w.end_s;
    } else {
      words.intervals.push_back(
          {w.start_s, w.end_s, i < tokens.size() ? tokens[i].display : w.token});
    }
    for (const AlignedPhone& p : w.phones)
      phones.intervals.push_back({p.start_s, p.end_s, p.phone});
  }
  grid.tiers = {words, phones};
  return grid;
}

}  // namespace swh::align
