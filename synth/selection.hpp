// Unit selection over one sequence of phrases (paper, section 3.3.1): for each phrase a sound
// and a motion are chosen together, minimising
//
//   Σ_p delivery_p(s_p, m_p) + Σ_p [ sound_join_p(s_{p-1}, s_p) + motion_join_p(m_{p-1}, m_p) ]
//
// The splice cost of the paper separates into a part that depends on the two sounds (pitch)
// and one that depends on the two motions (joints, frames from outside), which is what makes
// the exact dynamic program cheaper than the product of the states and what the factored A*
// search's heuristic is made of.
//
//   SelectionProblem problem = ...;           // costs of the candidates of each phrase
//   Selection best = select_dp(problem);      // exact
//   Selection same = select_astar(problem);   // exact, expanding fewer states
//   Selection varied = select_sampled(problem, {.seed = 7});
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swh::synth {

// A dense matrix, row-major.
struct CostMatrix {
  std::size_t rows = 0, columns = 0;
  std::vector<double> values;
  CostMatrix() = default;
  CostMatrix(std::size_t r, std::size_t c, double fill = 0)
      : rows(r), columns(c), values(r * c, fill) {}
  double operator()(std::size_t r, std::size_t c) const { return values[r * columns + c]; }
  double& operator()(std::size_t r, std::size_t c) { return values[r * columns + c]; }
};

struct SelectionStage {
  CostMatrix delivery;     // sounds × motions of this phrase
  CostMatrix sound_join;   // previous phrase's sounds × these sounds; empty for the first
  CostMatrix motion_join;  // previous phrase's motions × these motions; empty for the first
  std::size_t sounds() const { return delivery.rows; }
  std::size_t motions() const { return delivery.columns; }
};

struct SelectionProblem {
  std::vector<SelectionStage> stages;  // every stage has at least one sound and one motion
  std::size_t states() const;          // Σ sounds × motions: what the dynamic program visits
};

struct Selection {
  std::vector<std::size_t> sounds, motions;  // the chosen candidate of each stage
  double cost = 0;                           // of the choice under the problem's costs
  std::size_t states_expanded = 0;           // (stage, sound, motion) states expanded
};

// The cost of a choice under the problem's costs.
double selection_cost(const SelectionProblem& problem, const std::vector<std::size_t>& sounds,
                      const std::vector<std::size_t>& motions);

struct DpOptions {
  // 0: exact. Otherwise only the `beam` cheapest states of each stage are carried on.
  std::size_t beam = 0;
};

// The exact optimum (or, with a beam, the beam's best) by dynamic programming over
// (stage, sound, motion), in O(S·M·(S + M)) per stage rather than O((S·M)²): the best
// predecessor is found over sounds and motions in turn, which the separable splice cost allows.
// Throws swh::Error (invalid_argument) for a problem with no stages or an empty stage.
Selection select_dp(const SelectionProblem& problem, const DpOptions& options = {});

// The same optimum by A* search over (stage, sound, motion) states, its heuristic the exact
// costs-to-go of the sound-only and the motion-only problems (Klein & Manning's factored A*),
// each given a share of every delivery cost's lower bound. Consistent, so the first complete
// path taken from the queue is optimal.
Selection select_astar(const SelectionProblem& problem);

struct SampleOptions {
  std::uint64_t seed = 1;
  // Each cost term is multiplied by exp(spread × N(0, 1)) and raised by spread × |N(0, 1)|, so
  // that terms at zero (a recording replayed as it was) vary too.
  double spread = 0.3;
};
// A low-cost choice, not always the best: the dynamic program's optimum under costs each
// perturbed by a small random factor (the same seed gives the same choice). Its `cost` is
// under the unperturbed costs.
Selection select_sampled(const SelectionProblem& problem, const SampleOptions& options);

// A choice uniformly at random (for comparison: the paper's RR).
Selection select_random(const SelectionProblem& problem, std::uint64_t seed);

}  // namespace swh::synth
