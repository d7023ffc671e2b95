// Planning an utterance (paper, section 3.3.1): an application context → the generator's lattice
// of the phrase sequences valid in it → one wording → for each phrase its candidate sounds and
// motions → the units chosen together by the strategy asked for, with every cost term.
//
//   UnitLibrary library = UnitLibrary::load(file);
//   UtterancePlan plan = plan_utterance(library, author::Context::parse(json), {});
//   plan.phrases[0].sound, plan.total
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "author/context.hpp"
#include "swh/character.hpp"
#include "synth/costs.hpp"
#include "synth/selection.hpp"
#include "synth/unit_library.hpp"

namespace swh::synth {

// The public swh::Selection (swh/character.hpp), so that a game's choice needs no translation.
using Strategy = swh::Selection;
const char* strategy_name(Strategy strategy);  // "dp", "astar", "sample", "random"
// Throws swh::Error (invalid_argument) naming the strategies.
Strategy parse_strategy(const std::string& name);

struct PlanOptions {
  Strategy strategy = Strategy::dp;
  std::uint64_t seed = 1;  // the wording (and the sample, or the random choice)
  // The sample's or random choice's draws come from this stream of the seed (core/random.hpp):
  // a batch gives each context its own, so that equal seeds do not choose alike across them.
  std::uint64_t stream = 0;
  double spread = 0.3;   // of sample's perturbation
  std::size_t beam = 0;  // dp: 0 exact, else the states kept per phrase
  // Choose the wording too: plan up to this many of the context's wordings and keep the
  // cheapest (0: the wording is drawn with the seed).
  std::size_t wordings = 0;
  CostWeights weights;
};

struct PlannedPhrase {
  int edge = 0;  // network edge index
  std::string edge_id, text;
  std::size_t sound = 0, motion = 0;  // indices into the library's sounds() and motions()
  std::size_t sound_candidates = 0, motion_candidates = 0;
  double delivery = 0;
  SpliceTerms splice;  // with the phrase before; zero for the first
};

struct UtterancePlan {
  nlohmann::json context;  // the features it was planned for (null for a recorded line's own)
  std::vector<PlannedPhrase> phrases;
  double total = 0;
  std::string strategy;
  std::size_t wordings_planned = 1;
  std::size_t states = 0;           // (phrase, sound, motion) states of the chosen wording
  std::size_t states_expanded = 0;  // of them, what the solver expanded
};

// The selection problem of one wording (a path of the network, empty edges skipped). Throws
// swh::Error (not_found) when a phrase has no sound or no motion to realise it.
SelectionProblem selection_problem(const UnitLibrary& library, const author::Path& path,
                                   const CostWeights& weights);

// Throws swh::Error: not_found when no utterance of the grammar is valid in the context (saying
// which conditions fail) or a phrase has no units; invalid_argument for bad options.
UtterancePlan plan_utterance(const UnitLibrary& library, const author::Context& context,
                             const PlanOptions& options);

}  // namespace swh::synth
