#include "synth/batch.hpp"

#include <algorithm>
#include <set>

#include "swh/error.hpp"

namespace swh::synth {

nlohmann::json BatchStatistics::to_json() const {
  nlohmann::json failures = nlohmann::json::array();
  for (const BatchFailure& f : failed)
    failures.push_back({{"context", f.context}, {"error", f.error}});
  return {{"strategy", strategy},
          {"contexts", contexts},
          {"plans", plans},
          {"failed", failures},
          {"sound_units", sound_units},
          {"motion_units", motion_units},
          {"sound_units_used", sound_units_used},
          {"motion_units_used", motion_units_used},
          {"sound_patterns", sound_patterns},
          {"motion_patterns", motion_patterns},
          {"median_total", median_total},
          {"best_total", best_total},
          {"worst_total", worst_total}};
}

BatchStatistics plan_batch(const UnitLibrary& library, const std::vector<author::Context>& contexts,
                           PlanOptions options, std::size_t per_context,
                           const std::function<void(std::size_t, std::size_t)>& progress) {
  BatchStatistics out;
  out.strategy = strategy_name(options.strategy);
  out.contexts = contexts.size();
  out.sound_units = library.sounds().size();
  out.motion_units = library.motions().size();
  std::set<std::size_t> sounds, motions;
  std::set<std::vector<std::size_t>> sound_patterns, motion_patterns;
  std::vector<double> totals;
  for (std::size_t c = 0; c < contexts.size(); ++c) {
    options.stream = c + 1;
    for (std::uint64_t seed = 1; seed <= per_context; ++seed) {
      options.seed = seed;
      UtterancePlan plan;
      try {
        plan = plan_utterance(library, contexts[c], options);
      } catch (const Error& e) {
        out.failed.push_back({contexts[c].features(), e.message()});
        break;
      }
      std::vector<std::size_t> s, m;
      for (const PlannedPhrase& p : plan.phrases) {
        s.push_back(p.sound);
        m.push_back(p.motion);
      }
      sounds.insert(s.begin(), s.end());
      motions.insert(m.begin(), m.end());
      sound_patterns.insert(s);
      motion_patterns.insert(m);
      totals.push_back(plan.total);
    }
    if (progress) progress(c + 1, contexts.size());
  }
  std::sort(totals.begin(), totals.end());
  out.plans = totals.size();
  out.sound_units_used = sounds.size();
  out.motion_units_used = motions.size();
  out.sound_patterns = sound_patterns.size();
  out.motion_patterns = motion_patterns.size();
  if (!totals.empty()) {
    out.median_total = totals[totals.size() / 2];
    out.best_total = totals.front();
    out.worst_total = totals.back();
  }
  return out;
}

}  // namespace swh::synth
