// Many plans over many contexts and the paper's variety statistics (section 4): how many
// distinct units and patterns of units a strategy uses, and the scores of its utterances.
// Context c's plans use seeds 1…N, each on stream c + 1 of its seed (synth/plan.hpp), so that
// no two contexts' plans draw alike.
//
//   BatchStatistics s = plan_batch(library, author::load_contexts("contexts.jsonl"), options, 10);
//   s.motion_patterns   // distinct sequences of motion units over all plans
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "author/context.hpp"
#include "synth/plan.hpp"
#include "synth/unit_library.hpp"

namespace swh::synth {

struct BatchFailure {
  nlohmann::json context;
  std::string error;
};

struct BatchStatistics {
  std::string strategy;
  std::size_t contexts = 0, plans = 0;
  std::vector<BatchFailure> failed;  // contexts with no utterance, and why
  std::size_t sound_units = 0, motion_units = 0;
  std::size_t sound_units_used = 0, motion_units_used = 0;
  std::size_t sound_patterns = 0, motion_patterns = 0;
  double median_total = 0, best_total = 0, worst_total = 0;

  nlohmann::json to_json() const;
};

// `progress(done, contexts)` after each context.
BatchStatistics plan_batch(const UnitLibrary& library, const std::vector<author::Context>& contexts,
                           PlanOptions options, std::size_t per_context,
                           const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace swh::synth
