// Planning an utterance: wording, candidates, selection.
#include "synth/plan.hpp"

#include <limits>
#include <random>

#include "core/json_text.hpp"
#include "core/random.hpp"
#include "swh/error.hpp"

namespace swh::synth {
namespace {

Selection solve(const SelectionProblem& problem, const PlanOptions& o) {
  // The choice draws from a stream of its own, so that plans of other contexts with the same
  // seed do not pick the same candidate positions.
  const auto draws = [&] { return Random::stream(o.seed, o.stream).next(); };
  switch (o.strategy) {
    case Strategy::dp:
      return select_dp(problem, {o.beam});
    case Strategy::astar:
      return select_astar(problem);
    case Strategy::sample:
      return select_sampled(problem, {draws(), o.spread});
    case Strategy::random:
      return select_random(problem, draws());
  }
  return select_dp(problem);
}

std::vector<int> phrases_of(const author::Network& network, const author::Path& path) {
  std::vector<int> out;
  for (const int e : path)
    if (!network.edges[static_cast<std::size_t>(e)].empty()) out.push_back(e);
  return out;
}

[[noreturn]] void no_utterance(const author::Lattice& lattice, const author::Context& context) {
  std::string closest;
  const std::vector<author::ClosePath> paths = lattice.explain(1);
  if (!paths.empty()) {
    for (const int c : paths[0].failed_conditions) {
      closest += closest.empty() ? "" : ", ";
      closest += lattice.network().conditions[static_cast<std::size_t>(c)].text;
    }
  }
  throw Error(Errc::not_found,
              "no utterance of the grammar is valid in the context " +
                  json_text(context.features()) +
                  (closest.empty() ? "" : "; the closest fails " + closest),
              {}, "give the features those conditions test");
}

}  // namespace

const char* strategy_name(Strategy strategy) {
  switch (strategy) {
    case Strategy::dp:
      return "dp";
    case Strategy::astar:
      return "astar";
    case Strategy::sample:
      return "sample";
    case Strategy::random:
      return "random";
  }
  return "dp";
}

Strategy parse_strategy(const std::string& name) {
  for (const Strategy s : {Strategy::dp, Strategy::astar, Strategy::sample, Strategy::random})
    if (name == strategy_name(s)) return s;
  throw Error(Errc::invalid_argument, "no strategy \"" + name + "\"", {},
              "choose dp, astar, sample or random");
}

SelectionProblem selection_problem(const UnitLibrary& library, const author::Path& path,
                                   const CostWeights& weights) {
  const author::Network& network = library.network();
  SelectionProblem problem;
  const EdgeCandidates* before = nullptr;
  for (const int e : phrases_of(network, path)) {
    const author::Edge& edge = network.edges[static_cast<std::size_t>(e)];
    const EdgeCandidates& c = library.candidates(e);
    for (const auto& [units, what] : {std::pair{&c.sounds, "sound"}, {&c.motions, "motion"}}) {
      if (units->empty()) {
        throw Error(Errc::not_found,
                    "the phrase \"" + edge.text() + "\" (" + edge.id + ") has no " + what +
                        " unit to realise it",
                    {}, "record or review a take of it and build the unit database again");
      }
    }
    SelectionStage stage;
    stage.delivery = CostMatrix(c.sounds.size(), c.motions.size());
    for (std::size_t i = 0; i < c.sounds.size(); ++i)
      for (std::size_t j = 0; j < c.motions.size(); ++j)
        stage.delivery(i, j) = delivery_cost(library, c.sounds[i], c.motions[j], weights);
    if (before) {
      stage.sound_join = CostMatrix(before->sounds.size(), c.sounds.size());
      for (std::size_t i = 0; i < before->sounds.size(); ++i)
        for (std::size_t j = 0; j < c.sounds.size(); ++j)
          stage.sound_join(i, j) =
              sound_splice_cost(library, before->sounds[i], c.sounds[j], weights);
      stage.motion_join = CostMatrix(before->motions.size(), c.motions.size());
      for (std::size_t i = 0; i < before->motions.size(); ++i)
        for (std::size_t j = 0; j < c.motions.size(); ++j)
          stage.motion_join(i, j) =
              motion_splice_cost(library, before->motions[i], c.motions[j], weights);
    }
    problem.stages.push_back(std::move(stage));
    before = &c;
  }
  if (problem.stages.empty())
    throw Error(Errc::invalid_argument, "the utterance has no phrases to say");
  return problem;
}

UtterancePlan plan_utterance(const UnitLibrary& library, const author::Context& context,
                             const PlanOptions& options) {
  const author::Lattice lattice = library.generator().lattice(context);
  if (lattice.empty()) no_utterance(lattice, context);
  std::vector<author::Path> wordings;
  if (options.wordings > 0) {
    lattice.for_each(options.wordings, [&](const author::Path& p) {
      wordings.push_back(p);
      return true;
    });
  } else {
    Random random(options.seed);
    wordings.push_back(lattice.sample(random.engine()));
  }
  const author::Network& network = library.network();
  UtterancePlan plan;
  plan.context = context.features();
  plan.strategy = strategy_name(options.strategy);
  plan.wordings_planned = wordings.size();
  plan.total = std::numeric_limits<double>::infinity();
  for (const author::Path& path : wordings) {
    const SelectionProblem problem = selection_problem(library, path, options.weights);
    const Selection chosen = solve(problem, options);
    if (chosen.cost >= plan.total) continue;
    plan.total = chosen.cost;
    plan.states = problem.states();
    plan.states_expanded = chosen.states_expanded;
    plan.phrases.clear();
    const std::vector<int> phrases = phrases_of(network, path);
    for (std::size_t p = 0; p < phrases.size(); ++p) {
      const author::Edge& edge = network.edges[static_cast<std::size_t>(phrases[p])];
      const EdgeCandidates& c = library.candidates(phrases[p]);
      PlannedPhrase& out = plan.phrases.emplace_back();
      out.edge = phrases[p];
      out.edge_id = edge.id;
      out.text = edge.text();
      out.sound = c.sounds[chosen.sounds[p]];
      out.motion = c.motions[chosen.motions[p]];
      out.sound_candidates = c.sounds.size();
      out.motion_candidates = c.motions.size();
      out.delivery = problem.stages[p].delivery(chosen.sounds[p], chosen.motions[p]);
      if (p > 0) {
        const PlannedPhrase& prior = plan.phrases[p - 1];
        out.splice = splice_terms(library, prior.sound, prior.motion, out.sound, out.motion,
                                  options.weights);
      }
    }
  }
  return plan;
}

}  // namespace swh::synth
