// The solvers of unit selection.
#include "synth/selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "core/random.hpp"
#include "swh/error.hpp"

namespace swh::synth {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void check(const SelectionProblem& problem) {
  if (problem.stages.empty())
    throw Error(Errc::invalid_argument, "unit selection needs at least one phrase");
  for (std::size_t p = 0; p < problem.stages.size(); ++p) {
    const SelectionStage& s = problem.stages[p];
    const std::string where = "phrase " + std::to_string(p);
    if (s.sounds() == 0 || s.motions() == 0)
      throw Error(Errc::invalid_argument, where + " has no sound or no motion to choose from");
    if (p == 0) continue;
    const SelectionStage& before = problem.stages[p - 1];
    if (s.sound_join.rows != before.sounds() || s.sound_join.columns != s.sounds() ||
        s.motion_join.rows != before.motions() || s.motion_join.columns != s.motions())
      throw Error(Errc::invalid_argument, where + "'s join costs do not match its candidates");
  }
}

// The exact cost-to-go of the sound-only (or motion-only) projection of the problem, stage by
// stage: what remains after stage p from candidate c, counting joins and each later stage's
// share of its delivery's lower bound.
std::vector<std::vector<double>> costs_to_go(const SelectionProblem& problem, bool sounds,
                                             double share) {
  const std::size_t n = problem.stages.size();
  std::vector<std::vector<double>> own(n), to_go(n);
  for (std::size_t p = 0; p < n; ++p) {
    const CostMatrix& d = problem.stages[p].delivery;
    own[p].assign(sounds ? d.rows : d.columns, kInfinity);
    for (std::size_t s = 0; s < d.rows; ++s)
      for (std::size_t m = 0; m < d.columns; ++m) {
        double& least = own[p][sounds ? s : m];
        least = std::min(least, share * d(s, m));
      }
  }
  to_go[n - 1].assign(own[n - 1].size(), 0);
  for (std::size_t p = n - 1; p-- > 0;) {
    const CostMatrix& join =
        sounds ? problem.stages[p + 1].sound_join : problem.stages[p + 1].motion_join;
    to_go[p].assign(own[p].size(), kInfinity);
    for (std::size_t a = 0; a < join.rows; ++a)
      for (std::size_t b = 0; b < join.columns; ++b)
        to_go[p][a] = std::min(to_go[p][a], join(a, b) + own[p + 1][b] + to_go[p + 1][b]);
  }
  return to_go;
}

SelectionProblem perturbed(const SelectionProblem& problem, const SampleOptions& options) {
  Random random(options.seed);
  SelectionProblem out = problem;
  for (SelectionStage& stage : out.stages) {
    for (CostMatrix* m : {&stage.delivery, &stage.sound_join, &stage.motion_join})
      for (double& v : m->values) {
        const double scale = std::exp(options.spread * random.normal());
        v = v * scale + options.spread * std::abs(random.normal());
      }
  }
  return out;
}

}  // namespace

std::size_t SelectionProblem::states() const {
  std::size_t n = 0;
  for (const SelectionStage& s : stages) n += s.sounds() * s.motions();
  return n;
}

double selection_cost(const SelectionProblem& problem, const std::vector<std::size_t>& sounds,
                      const std::vector<std::size_t>& motions) {
  double cost = 0;
  for (std::size_t p = 0; p < problem.stages.size(); ++p) {
    const SelectionStage& stage = problem.stages[p];
    cost += stage.delivery(sounds[p], motions[p]);
    if (p > 0) {
      cost += stage.sound_join(sounds[p - 1], sounds[p]);
      cost += stage.motion_join(motions[p - 1], motions[p]);
    }
  }
  return cost;
}

Selection select_dp(const SelectionProblem& problem, const DpOptions& options) {
  check(problem);
  const std::size_t n = problem.stages.size();
  // best[s, m]: the least cost of stages 0..p ending in (s, m); from[p][s, m]: its predecessor.
  CostMatrix best = problem.stages[0].delivery;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> from(n);
  const auto keep_beam = [&](CostMatrix& costs) {
    if (options.beam == 0 || costs.values.size() <= options.beam) return;
    std::vector<double> sorted = costs.values;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(options.beam - 1),
                     sorted.end());
    const double limit = sorted[options.beam - 1];
    for (double& v : costs.values)
      if (v > limit) v = kInfinity;
  };
  keep_beam(best);
  for (std::size_t p = 1; p < n; ++p) {
    const SelectionStage& stage = problem.stages[p];
    const std::size_t S = stage.sounds(), M = stage.motions();
    const std::size_t S0 = best.rows, M0 = best.columns;
    // via_sound(s, m0): the best way to reach sound s having come from motion m0.
    CostMatrix via_sound(S, M0, kInfinity);
    std::vector<std::size_t> via_sound_from(S * M0, 0);
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t m0 = 0; m0 < M0; ++m0)
        for (std::size_t s0 = 0; s0 < S0; ++s0) {
          const double c = best(s0, m0) + stage.sound_join(s0, s);
          if (c < via_sound(s, m0)) {
            via_sound(s, m0) = c;
            via_sound_from[s * M0 + m0] = s0;
          }
        }
    CostMatrix next(S, M, kInfinity);
    from[p].assign(S * M, {0, 0});
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t m = 0; m < M; ++m) {
        double least = kInfinity;
        std::size_t least_m0 = 0;
        for (std::size_t m0 = 0; m0 < M0; ++m0) {
          const double c = via_sound(s, m0) + stage.motion_join(m0, m);
          if (c < least) {
            least = c;
            least_m0 = m0;
          }
        }
        next(s, m) = least + stage.delivery(s, m);
        from[p][s * M + m] = {via_sound_from[s * M0 + least_m0], least_m0};
      }
    keep_beam(next);
    best = std::move(next);
  }
  Selection out;
  out.sounds.resize(n);
  out.motions.resize(n);
  const auto last = std::min_element(best.values.begin(), best.values.end());
  std::size_t at = static_cast<std::size_t>(last - best.values.begin());
  out.sounds[n - 1] = at / best.columns;
  out.motions[n - 1] = at % best.columns;
  for (std::size_t p = n - 1; p > 0; --p) {
    const auto [s0, m0] = from[p][out.sounds[p] * problem.stages[p].motions() + out.motions[p]];
    out.sounds[p - 1] = s0;
    out.motions[p - 1] = m0;
  }
  out.cost = selection_cost(problem, out.sounds, out.motions);
  out.states_expanded = problem.states();
  return out;
}

Selection select_astar(const SelectionProblem& problem) {
  check(problem);
  const std::size_t n = problem.stages.size();
  // Three admissible, consistent heuristics — the delivery's lower bound given to the sounds,
  // to the motions, or shared — and their maximum, which is both too.
  struct Projection {
    std::vector<std::vector<double>> sound, motion;
  };
  std::vector<Projection> projections;
  for (const double share : {0.0, 0.5, 1.0})
    projections.push_back(
        {costs_to_go(problem, true, share), costs_to_go(problem, false, 1.0 - share)});
  const auto heuristic = [&](std::size_t p, std::size_t s, std::size_t m) {
    double h = 0;
    for (const Projection& j : projections) h = std::max(h, j.sound[p][s] + j.motion[p][m]);
    return h;
  };
  // States are numbered stage by stage; g and the predecessor kept per state.
  std::vector<std::size_t> first(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    first[p + 1] = first[p] + problem.stages[p].sounds() * problem.stages[p].motions();
  std::vector<double> g(first[n], kInfinity);
  std::vector<std::size_t> parent(first[n], first[n]);
  std::vector<char> closed(first[n], 0);
  using Entry = std::pair<double, std::size_t>;  // f, state
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const SelectionStage& start = problem.stages[0];
  for (std::size_t s = 0; s < start.sounds(); ++s)
    for (std::size_t m = 0; m < start.motions(); ++m) {
      const std::size_t id = s * start.motions() + m;
      g[id] = start.delivery(s, m);
      open.push({g[id] + heuristic(0, s, m), id});
    }
  Selection out;
  std::size_t goal = first[n];
  while (!open.empty()) {
    const std::size_t id = open.top().second;
    open.pop();
    if (closed[id]) continue;
    closed[id] = 1;
    const std::size_t p =
        static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), id) - first.begin()) -
        1;
    if (p == n - 1) {
      goal = id;
      break;
    }
    ++out.states_expanded;
    const std::size_t M = problem.stages[p].motions();
    const std::size_t s = (id - first[p]) / M, m = (id - first[p]) % M;
    const SelectionStage& next = problem.stages[p + 1];
    for (std::size_t s2 = 0; s2 < next.sounds(); ++s2) {
      const double via_sound = g[id] + next.sound_join(s, s2);
      for (std::size_t m2 = 0; m2 < next.motions(); ++m2) {
        const std::size_t to = first[p + 1] + s2 * next.motions() + m2;
        if (closed[to]) continue;
        const double c = via_sound + next.motion_join(m, m2) + next.delivery(s2, m2);
        if (c < g[to]) {
          g[to] = c;
          parent[to] = id;
          open.push({c + heuristic(p + 1, s2, m2), to});
        }
      }
    }
  }
  if (goal == first[n])
    throw Error(Errc::invalid_argument, "unit selection found no choice of finite cost");
  out.sounds.resize(n);
  out.motions.resize(n);
  for (std::size_t p = n, id = goal; p-- > 0; id = parent[id]) {
    const std::size_t M = problem.stages[p].motions();
    out.sounds[p] = (id - first[p]) / M;
    out.motions[p] = (id - first[p]) % M;
  }
  out.cost = selection_cost(problem, out.sounds, out.motions);
  return out;
}

Selection select_sampled(const SelectionProblem& problem, const SampleOptions& options) {
  check(problem);
  Selection out = select_dp(perturbed(problem, options));
  out.cost = selection_cost(problem, out.sounds, out.motions);
  return out;
}

Selection select_random(const SelectionProblem& problem, std::uint64_t seed) {
  check(problem);
  Random random(seed);
  Selection out;
  for (const SelectionStage& stage : problem.stages) {
    out.sounds.push_back(random.below(stage.sounds()));
    out.motions.push_back(random.below(stage.motions()));
  }
  out.cost = selection_cost(problem, out.sounds, out.motions);
  return out;
}

}  // namespace swh::synth
