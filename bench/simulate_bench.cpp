// The capture simulator at session scale: 20 takes of the tutor script (5 renditions), every
// stream written. Target (issue 5): under 30 s on one core.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>

#include "simulate/session.hpp"

namespace {

void BM_SimulateTwentyTakes(benchmark::State& state) {
  swh::simulate::SimulateOptions options;
  options.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  options.renditions = 5;
  options.out =
      (std::filesystem::temp_directory_path() / ("swh_bench_session_" + std::to_string(::getpid())))
          .string();
  if (!std::filesystem::exists(options.skeleton)) {
    state.SkipWithError("assimp-testmodels is absent");
    return;
  }
  std::size_t takes = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(options.out);
    takes = swh::simulate::simulate_session(options).takes.size();
  }
  std::filesystem::remove_all(options.out);
  state.counters["takes"] = static_cast<double>(takes);
}
BENCHMARK(BM_SimulateTwentyTakes)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
