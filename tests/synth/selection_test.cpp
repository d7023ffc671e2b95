// The solvers of unit selection on many random problems: the dynamic program against brute
// force, A* against the dynamic program (the same optimum, never more states), the beam, the
// sampler and the random choice.
#include "synth/selection.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "swh/error.hpp"

namespace swh::synth {
namespace {

CostMatrix random_matrix(std::size_t rows, std::size_t columns, std::mt19937_64& rng,
                         double scale) {
  CostMatrix m(rows, columns);
  std::uniform_real_distribution<double> u(0, scale);
  for (double& v : m.values) v = u(rng);
  return m;
}

// Random candidates and costs; `phrases` × up to `most` sounds and motions.
SelectionProblem random_problem(std::mt19937_64& rng, std::size_t phrases, std::size_t most) {
  std::uniform_int_distribution<std::size_t> count(1, most);
  SelectionProblem problem;
  std::size_t sounds = 0, motions = 0;
  for (std::size_t p = 0; p < phrases; ++p) {
    SelectionStage stage;
    const std::size_t s = count(rng), m = count(rng);
    stage.delivery = random_matrix(s, m, rng, 10);
    if (p > 0) {
      stage.sound_join = random_matrix(sounds, s, rng, 10);
      stage.motion_join = random_matrix(motions, m, rng, 10);
    }
    sounds = s;
    motions = m;
    problem.stages.push_back(std::move(stage));
  }
  return problem;
}

double brute_force(const SelectionProblem& problem) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> s(problem.stages.size(), 0), m(problem.stages.size(), 0);
  for (;;) {
    best = std::min(best, selection_cost(problem, s, m));
    std::size_t p = 0;
    for (; p < problem.stages.size(); ++p) {  // the next (s, m) choice, like an odometer
      if (++m[p] < problem.stages[p].motions()) break;
      m[p] = 0;
      if (++s[p] < problem.stages[p].sounds()) break;
      s[p] = 0;
    }
    if (p == problem.stages.size()) return best;
  }
}

TEST(Selection, DynamicProgramFindsTheOptimum) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const SelectionProblem problem = random_problem(rng, 1 + trial % 4, 3);
    const Selection dp = select_dp(problem);
    EXPECT_NEAR(dp.cost, brute_force(problem), 1e-9) << "trial " << trial;
    EXPECT_DOUBLE_EQ(dp.cost, selection_cost(problem, dp.sounds, dp.motions));
    EXPECT_EQ(dp.states_expanded, problem.states());
  }
}

TEST(Selection, AStarEqualsTheDynamicProgram) {
  std::mt19937_64 rng(5);
  std::size_t expanded = 0, visited = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const SelectionProblem problem = random_problem(rng, 1 + trial % 7, 2 + trial % 11);
    const Selection dp = select_dp(problem);
    const Selection astar = select_astar(problem);
    ASSERT_NEAR(astar.cost, dp.cost, 1e-9) << "trial " << trial;
    EXPECT_DOUBLE_EQ(astar.cost, selection_cost(problem, astar.sounds, astar.motions));
    EXPECT_LE(astar.states_expanded, problem.states());
    expanded += astar.states_expanded;
    visited += problem.states();
  }
  // Even with costs that have no structure, the factored heuristic spares most states.
  EXPECT_LT(expanded, visited / 2) << expanded << " of " << visited;
}

TEST(Selection, ABeamKeepsTheBestItCanAndNoMore) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const SelectionProblem problem = random_problem(rng, 5, 6);
    const double exact = select_dp(problem).cost;
    EXPECT_NEAR(select_dp(problem, {problem.states()}).cost, exact, 1e-9);
    const Selection narrow = select_dp(problem, {1});
    EXPECT_GE(narrow.cost, exact - 1e-9);
    EXPECT_DOUBLE_EQ(narrow.cost, selection_cost(problem, narrow.sounds, narrow.motions));
  }
}

TEST(Selection, SamplingVariesWithTheSeedAndStaysCheap) {
  std::mt19937_64 rng(8);
  const SelectionProblem problem = random_problem(rng, 5, 8);
  const double best = select_dp(problem).cost;
  const Selection a = select_sampled(problem, {42, 0.3});
  const Selection b = select_sampled(problem, {42, 0.3});
  EXPECT_EQ(a.sounds, b.sounds) << "a seed repeats";
  EXPECT_EQ(a.motions, b.motions);
  EXPECT_NEAR(select_sampled(problem, {1, 0.0}).cost, best, 1e-9) << "no spread: the optimum";
  std::set<std::vector<std::size_t>> patterns;
  double random_total = 0, sampled_total = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Selection s = select_sampled(problem, {seed, 0.3});
    EXPECT_GE(s.cost, best - 1e-9);
    patterns.insert(s.sounds);
    sampled_total += s.cost;
    random_total += select_random(problem, seed).cost;
  }
  EXPECT_GT(patterns.size(), 1u) << "sampling varies the choice";
  EXPECT_LT(sampled_total, random_total) << "and stays cheaper than choosing at random";
}

TEST(Selection, RandomChoicesAreValidAndRepeatable) {
  std::mt19937_64 rng(2);
  const SelectionProblem problem = random_problem(rng, 6, 5);
  const Selection a = select_random(problem, 9), b = select_random(problem, 9);
  EXPECT_EQ(a.sounds, b.sounds);
  for (std::size_t p = 0; p < problem.stages.size(); ++p) {
    EXPECT_LT(a.sounds[p], problem.stages[p].sounds());
    EXPECT_LT(a.motions[p], problem.stages[p].motions());
  }
}

TEST(Selection, MalformedProblemsAreRefused) {
  EXPECT_THROW(select_dp({}), Error);
  SelectionProblem problem;
  problem.stages.resize(2);
  problem.stages[0].delivery = CostMatrix(2, 2);
  problem.stages[1].delivery = CostMatrix(2, 2);
  problem.stages[1].sound_join = CostMatrix(3, 2);  // three sounds before, not two
  problem.stages[1].motion_join = CostMatrix(2, 2);
  EXPECT_THROW(select_astar(problem), Error);
  problem.stages[1].sound_join = CostMatrix(2, 2);
  problem.stages[0].delivery = CostMatrix(0, 2);
  EXPECT_THROW(select_dp(problem), Error);
}

}  // namespace
}  // namespace swh::synth
