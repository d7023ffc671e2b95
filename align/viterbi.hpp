// The Viterbi search of swh's aligner: the best path through a network of three-state phone
// HMMs (align/hmm_network.hpp) over a take's senone scores, with the frame each state was
// entered. The recursion is pocketsphinx's (hmm.c): a frame's score is added to every state,
// then each state keeps the better of staying and coming from the state before it; a node's
// first state is entered from another node's exit in the next frame. States further than
// `beam` below the frame's best are dropped.
//
//   HmmNetwork n = forced_network(model, pronunciations);
//   ViterbiPath p = viterbi(model, n, scorer.score(features, network_senones(model, n)));
//   p.nodes[0].states[1]   // the frame the first node's second state was entered
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "align/acoustic_model.hpp"
#include "align/hmm_network.hpp"
#include "align/senone_scores.hpp"

namespace swh::align {

struct PathNode {
  int node = 0;
  std::array<int, 3> states{};  // the frame each state was entered
  int end = 0;                  // one past its last frame
  double score = 0;             // the path's score over its frames (emissions and transitions)
};

struct ViterbiPath {
  std::vector<PathNode> nodes;
  double score = 0;  // the whole path's, natural log
};

struct ViterbiOptions {
  double beam = 230;  // nats below the frame's best (pocketsphinx's -beam 1e-100)
};

// Every senone the network's phones are scored by.
std::vector<int> network_senones(const AcousticModel& model, const HmmNetwork& network);

// Which senone each of `frames` frames spends in along the path (by its nodes' state entry
// frames); -1 for a frame the path does not cover.
std::vector<int> frame_senones(const AcousticModel& model, const HmmNetwork& network,
                               const ViterbiPath& path, std::size_t frames);

// nullopt when no path reaches an end (the utterance is shorter than the network allows, or
// the beam lost every path).
std::optional<ViterbiPath> viterbi(const AcousticModel& model, const HmmNetwork& network,
                                   const SenoneScores& scores, const ViterbiOptions& options = {});

}  // namespace swh::align
