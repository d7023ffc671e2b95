// A network of phone HMMs that a Viterbi search runs over (align/viterbi.hpp): the text's words
// in order, each by any of its pronunciations, with triphones whose contexts cross the words
// (a word's first phone has one copy for each phone the word before can end with, and one for a
// pause; likewise its last phone for the word after), and a pause that may or may not come
// before, between and after the words.
//
//   HmmNetwork n = forced_network(model, {{{"HH", "AH", "L", "OW"}}, {{"W", "ER", "L", "D"}}});
//   n.nodes[k].kind, .word  // a phone of which word, or a pause before which
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "align/acoustic_model.hpp"

namespace swh::align {

struct HmmArc {
  int to = 0;
  float log_weight = 0;  // ln of the arc's probability, added on taking it
};

enum class HmmNodeKind : std::uint8_t {
  word,         // a phone of word `word`
  pause,        // a pause before word `word` (the number of words: after the last)
  inserted,     // a phone of speech the text does not have, before word `word`
  substituted,  // a phone of what was said instead of word `word`
};

struct HmmNode {
  HmmNodeKind kind = HmmNodeKind::word;
  int phone = 0;        // the model's phone (its senones and transition matrix)
  int word = 0;         // the text's word it belongs to or comes before (see kind)
  int variant = 0;      // which of the word's pronunciations
  int position = 0;     // the phone's place in that pronunciation
  float frame_log = 0;  // ln, added in every frame spent in the node
  std::vector<HmmArc> next;
};

struct HmmNetwork {
  std::vector<HmmNode> nodes;
  std::vector<HmmArc> starts;  // nodes the first frame may be in, with their weights
  std::vector<HmmArc> ends;    // nodes whose exit may end the utterance, with their weights
};

// The weights (ln) of misreadings as paths of their own: instead of a word, or between two, a
// loop of context-independent phones (what was said instead, or besides); a word skipped. The
// defaults are calibrated on real read speech and simulated sessions (docs/align.md).
struct MisreadWeights {
  double substitution_log = -60, insertion_log = -80, deletion_log = -80;
  // Speech before the first word or after the last, which a pause would otherwise absorb.
  double edge_insertion_log = -20;
  double phone_log = -12;  // every phone of a loop
};

struct ForcedNetworkOptions {
  double pause_probability = 0.1;  // of a pause between two words, before the first, after the last
  std::optional<MisreadWeights> misreads;  // none: the text's words only
  // Added in every frame of a loop: how much better than the text's words the context-free
  // phones fit this voice anyway, so that only a word far worse than the voice's usual goes.
  double loop_frame_log = 0;
};

// Any sequence of the model's context-independent phones and pauses (SIL), each phone entered
// with `phone_log` (ln): what the best phones would have fitted, whatever the text.
HmmNetwork phone_loop_network(const AcousticModel& model, double phone_log = 0);

// `words[i]`: word i's pronunciations, each a list of the model's CI phone names (CMU phones:
// "AA", "B", …). Throws swh::Error (invalid_argument) for no words, a word with no
// pronunciation, or a phone the model lacks.
HmmNetwork forced_network(const AcousticModel& model,
                          const std::vector<std::vector<std::vector<std::string>>>& words,
                          const ForcedNetworkOptions& options = {});

}  // namespace swh::align
