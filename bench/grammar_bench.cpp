// Authoring at scale: compiling and counting a grammar of more than 10^9 utterances, building
// the lattice of one context, and writing a script. Targets (issue 3): compile + count < 1 s,
// lattice < 50 µs.
#include <benchmark/benchmark.h>

#include <string>

#include "author/generator.hpp"
#include "author/grammar.hpp"
#include "author/network.hpp"
#include "author/path_count.hpp"
#include "author/script.hpp"

namespace {

// `slots` phrases in a row, each with `wordings` alternative wordings under conditions:
// wordings^slots utterances (10 × 10 gives 10^10).
std::string slot_grammar(int slots, int wordings) {
  std::string text = "Start ->";
  for (int s = 0; s < slots; ++s) text += " Slot" + std::to_string(s);
  text += "\n";
  for (int s = 0; s < slots; ++s) {
    for (int w = 0; w < wordings; ++w) {
      text += "Slot" + std::to_string(s) + " -> word" + std::to_string(w) + " of slot" +
              std::to_string(s) + " %\n  IF: f" + std::to_string(s) + "(cxt) = v" +
              std::to_string(w % 3) + "\n  AS: fn" + std::to_string(s) + "\n";
    }
  }
  return text;
}

void BM_CompileAndCountTenBillion(benchmark::State& state) {
  std::string text = slot_grammar(10, 10);
  for (auto _ : state) {
    swh::author::Network network =
        swh::author::compile_network(swh::author::parse_grammar(text, "slots"));
    swh::author::NetworkCounts counts = swh::author::count_network(network);
    benchmark::DoNotOptimize(counts);
    if (counts.utterances != swh::author::BigCount(10000000000ULL)) state.SkipWithError("count");
  }
}
BENCHMARK(BM_CompileAndCountTenBillion)->Unit(benchmark::kMillisecond);

void BM_CompileAndCountTenToTheFortyFive(benchmark::State& state) {
  std::string text = slot_grammar(45, 10);
  for (auto _ : state) {
    swh::author::Network network =
        swh::author::compile_network(swh::author::parse_grammar(text, "slots"));
    benchmark::DoNotOptimize(swh::author::count_network(network));
  }
}
BENCHMARK(BM_CompileAndCountTenToTheFortyFive)->Unit(benchmark::kMillisecond);

void BM_KitchenLattice(benchmark::State& state) {
  swh::author::Generator generator(swh::author::compile_network(
      swh::author::load_grammar(SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar")));
  swh::author::Context cxt = swh::author::Context::parse(
      R"({"first-turn": false, "result": "bad", "dish": "soup", "fault": "salty",
          "next-step": "taste", "urgent": true, "mood": "low"})");
  for (auto _ : state) {
    swh::author::Lattice lattice = generator.lattice(cxt);
    benchmark::DoNotOptimize(lattice.count());
  }
}
BENCHMARK(BM_KitchenLattice)->Unit(benchmark::kMicrosecond);

void BM_KitchenScript(benchmark::State& state) {
  swh::author::Network network = swh::author::compile_network(
      swh::author::load_grammar(SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar"));
  for (auto _ : state) {
    benchmark::DoNotOptimize(swh::author::write_script(network, {3, 1}));
  }
}
BENCHMARK(BM_KitchenScript)->Unit(benchmark::kMillisecond);

}  // namespace
