// Proposals for analysts over simulated sessions (the kitchen grammar's script twice, the
// tutor's four times, each with two seeds; ingested and aligned as a capture day's takes are):
// how fast the proposer runs per second of take, and how its pitch-accent, stroke and phase
// proposals meet the simulator's truth.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "ingest/take_ingest.hpp"
#include "review/session_proposals.hpp"
#include "simulate/session.hpp"
#include "simulate/truth_score.hpp"
#include "store/session.hpp"

namespace {

namespace fs = std::filesystem;

// state.range(0): 0 the kitchen grammar (two renditions), 1 the tutor (four); range(1): seed.
void BM_ProposeSimulatedSession(benchmark::State& state) {
  if (!fs::exists(swh::simulate::SimulateOptions{}.skeleton)) {
    state.SkipWithError("assimp-testmodels is absent");
    return;
  }
  // Made afresh each run: the simulator's truth changes with the simulator.
  const bool kitchen = state.range(0) == 0;
  const fs::path root = fs::path(SWH_BENCH_DATA) / "propose-session";
  fs::remove_all(root);
  swh::simulate::SimulateOptions o;
  o.grammar = kitchen ? SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar"
                      : SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  o.out = (root / "session").string();
  o.renditions = kitchen ? 2 : 4;
  o.seed = static_cast<std::uint64_t>(state.range(1));
  swh::simulate::simulate_session(o);
  swh::store::Store store =
      swh::store::Store::open((root / "store").string(), swh::store::Store::Mode::create);
  swh::store::SessionSpec spec;
  spec.name = "simulated";
  spec.grammar = o.grammar;
  spec.renditions = o.renditions;
  spec.seed = o.seed;
  spec.mocap_origin = "00:00:00:00";
  swh::store::create_session(store, spec);
  double audio_s = 0;
  for (const swh::ingest::IngestOutcome& took :
       swh::ingest::ingest_take_folders(store, "simulated", o.out)) {
    for (const swh::store::StreamRecord& s : store.catalog().streams().of_take(took.take_id)) {
      if (s.kind == swh::StreamKind::audio) audio_s += s.duration_s;
    }
  }
  swh::align::Aligner aligner;
  swh::align::align_session(store, aligner, "simulated", {});

  swh::review::SessionProposeOptions again;
  again.force = true;
  std::vector<swh::review::TakeProposals> done;
  for (auto _ : state) done = swh::review::propose_session(store, "simulated", again);

  swh::simulate::ProposalScore score;
  swh::store::Catalog& catalog = store.catalog();
  const swh::store::SessionRecord session = swh::store::require_session(store, "simulated");
  for (const swh::review::TakeProposals& t : done) {
    const swh::store::TakeRecord take = swh::store::require_take(catalog, session, t.take);
    score += swh::simulate::score_against_truth(
        catalog.proposals().of_run(catalog.proposals().latest_run(take.id)->id),
        o.out + "/S01_" + t.take + "/truth.json", t.take);
  }
  auto share = [](std::size_t met, std::size_t of) {
    return of ? static_cast<double>(met) / static_cast<double>(of) : 0.0;
  };
  auto median_ms = [](std::vector<double> errors) {
    if (errors.empty()) return 0.0;
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return 1000 * errors[errors.size() / 2];
  };
  state.counters["takes"] = static_cast<double>(done.size());
  state.counters["audio_s"] = audio_s;
  state.counters["rtf"] = benchmark::Counter(
      audio_s, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["phrases"] = static_cast<double>(score.phrases);
  state.counters["accents_50ms"] = share(score.accents_met, score.phrases);
  state.counters["accent_median_ms"] = median_ms(score.accent_errors_s);
  state.counters["gestures"] = static_cast<double>(score.gestures);
  state.counters["strokes_50ms"] = share(score.strokes_met, score.gestures);
  state.counters["phases_100ms"] = share(score.phase_boundaries_met, score.phase_boundaries);
  for (const std::string& miss : score.misses) std::fprintf(stderr, "%s\n", miss.c_str());
}
BENCHMARK(BM_ProposeSimulatedSession)
    ->ArgNames({"kitchen0_tutor1", "seed"})
    ->Args({0, 5})
    ->Args({0, 11})
    ->Args({1, 3})
    ->Args({1, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
