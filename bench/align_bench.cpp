// Forced alignment (issues 7 and 25): speed as a fraction of real time on one core (issue 25's
// target ≤ 0.02 for a 60 s take, the counter `rtf`), and accuracy against gold word boundaries
// (`within_20ms`, `within_25ms`, `median_ms`, `mean_ms`): the TIMIT sentence of
// ../shared/fixtures (hand labels), the pocketsphinx test utterances (speed only: they have
// transcripts, not times), the simulator's espeak-ng takes (exact phone times), aligned alone
// or, as a session's are, with the voice learnt from all of them. The model is loaded once,
// outside the timing, as the session aligner does; learning the voice is timed.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "align/aligner.hpp"
#include "align/evaluate.hpp"
#include "align/normalise.hpp"
#include "core/file.hpp"
#include "formats/audio.hpp"
#include "simulate/session.hpp"
#include "simulate/truth.hpp"

namespace {

namespace fs = std::filesystem;

struct Utterance {
  std::vector<float> samples;
  int rate = 0;
  std::vector<std::string> words;
  std::vector<swh::align::TimedLabel> gold;  // empty when there is none
};

swh::align::Aligner& aligner() {
  static swh::align::Aligner shared;
  return shared;
}

Utterance load(const std::string& path, const std::string& text,
               std::vector<swh::align::TimedLabel> gold = {}) {
  Utterance u;
  u.rate = swh::formats::read_audio_info(path).sample_rate;
  u.samples = swh::formats::read_audio_channel(path, 0);
  for (const swh::align::AlignedToken& t : swh::align::alignment_tokens(text))
    u.words.push_back(t.token);
  u.gold = std::move(gold);
  return u;
}

void run(benchmark::State& state, const std::vector<Utterance>& utterances,
         bool session_voice = false) {
  if (utterances.empty()) {
    state.SkipWithError("no recordings");
    return;
  }
  // Every decoder the aligner makes on first need is made before the timing.
  aligner().align(utterances.front().samples, utterances.front().rate, utterances.front().words);
  double audio_s = 0;
  std::vector<swh::align::BoundaryErrors> parts;
  std::size_t flagged = 0;
  for (auto _ : state) {
    parts.clear();
    audio_s = 0;
    flagged = 0;
    std::unique_ptr<swh::align::SenoneScorer> voice;
    if (session_voice) {
      swh::align::SpeakerFrames frames(aligner().model());
      swh::align::AlignOptions first;
      first.check = false;
      for (const Utterance& u : utterances)
        aligner().align(u.samples, u.rate, u.words, first, nullptr, &frames);
      voice = aligner().voice(frames.solve());
    }
    for (const Utterance& u : utterances) {
      swh::align::Alignment a = aligner().align(u.samples, u.rate, u.words, {}, voice.get());
      flagged += !a.misreads.empty();
      audio_s += a.duration_s;
      if (!u.gold.empty()) {
        std::vector<swh::align::TimedLabel> test;
        for (const swh::align::AlignedWord& w : a.words)
          test.push_back({w.token, w.start_s, w.end_s});
        parts.push_back(swh::align::compare_boundaries(u.gold, test));
      }
    }
  }
  state.counters["audio_s"] = audio_s;
  state.counters["flagged"] = static_cast<double>(flagged);
  // Seconds of work per second of audio.
  state.counters["rtf"] = benchmark::Counter(
      audio_s, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (!parts.empty()) {
    swh::align::BoundaryErrors all = swh::align::pool(parts);
    state.counters["boundaries"] = static_cast<double>(all.errors_s.size());
    state.counters["within_10ms"] = all.within_10ms;
    state.counters["within_20ms"] =
        static_cast<double>(std::count_if(all.errors_s.begin(), all.errors_s.end(),
                                          [](double e) { return e <= 0.020; })) /
        static_cast<double>(all.errors_s.size());
    state.counters["mean_ms"] = all.mean_ms;
    state.counters["within_25ms"] = all.within_25ms;
    state.counters["within_50ms"] = all.within_50ms;
    state.counters["median_ms"] = all.median_ms;
  }
}

void BM_AlignTimit(benchmark::State& state) {
  const std::string dir = SWH_SOURCE_ROOT "/../shared/fixtures/speech/timit-fvmh0";
  std::vector<Utterance> u;
  if (fs::exists(dir))
    u.push_back(load(dir + "/sa1.wav", "she had your dark suit in greasy wash water all year",
                     swh::align::read_timit_labels(dir + "/sa1.wrd")));
  run(state, u);
}
BENCHMARK(BM_AlignTimit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AlignPocketsphinxTestdata(benchmark::State& state) {
  const std::string dir = "/usr/share/pocketsphinx/test/data/librivox";
  std::vector<Utterance> u;
  if (fs::exists(dir)) {
    std::istringstream in(swh::read_file(dir + "/transcription"));
    for (std::string line; std::getline(in, line);) {
      std::string id = line.substr(line.rfind('(') + 1);
      id.pop_back();
      std::string text = line.substr(line.find("<s>") + 3);
      text = text.substr(0, text.find("</s>"));
      u.push_back(load(dir + "/" + id + ".wav", text));
    }
  }
  run(state, u);
}
BENCHMARK(BM_AlignPocketsphinxTestdata)->Unit(benchmark::kMillisecond)->UseRealTime();

// The simulated kitchen session's takes, one utterance per take.
std::vector<Utterance> kitchen_takes() {
  const fs::path folder = fs::path(SWH_BENCH_DATA) / "align-kitchen";
  std::vector<Utterance> u;
  if (!fs::exists(swh::simulate::SimulateOptions{}.skeleton)) return u;
  if (!fs::exists(folder / "session.json")) {
    swh::simulate::SimulateOptions o;
    o.grammar = SWH_PROJECT_FIXTURES "/grammars/kitchen.grammar";
    o.out = folder.string();
    swh::simulate::simulate_session(o);
  }
  std::vector<fs::path> takes;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_directory()) takes.push_back(entry.path());
  std::sort(takes.begin(), takes.end());
  for (const fs::path& take : takes) {
    const swh::simulate::TakeTruth truth =
        swh::simulate::read_truth((take / "truth.json").string());
    std::string text;
    std::vector<swh::align::TimedLabel> gold;
    for (const swh::simulate::TruthWord& w : truth.words) {
      text += w.text + " ";
      gold.push_back({w.text, w.start_s, w.end_s});
    }
    u.push_back(load((take / truth.streams.at(swh::StreamKind::audio).file).string(), text, gold));
  }
  return u;
}

void BM_AlignSimulatedKitchenTakes(benchmark::State& state) {
  run(state, kitchen_takes());
}
BENCHMARK(BM_AlignSimulatedKitchenTakes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_AlignSimulatedKitchenSession(benchmark::State& state) {
  run(state, kitchen_takes(), true);
}
BENCHMARK(BM_AlignSimulatedKitchenSession)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// The same takes as one long recording (about 200 s), aligned piece by piece between pauses.
void BM_AlignLongTake(benchmark::State& state) {
  std::vector<Utterance> long_take;
  for (Utterance& u : kitchen_takes()) {
    if (long_take.empty()) long_take.push_back({{}, u.rate, {}, {}});
    Utterance& all = long_take.front();
    const double offset_s = static_cast<double>(all.samples.size()) / all.rate;
    all.samples.insert(all.samples.end(), u.samples.begin(), u.samples.end());
    all.words.insert(all.words.end(), u.words.begin(), u.words.end());
    for (swh::align::TimedLabel& g : u.gold)
      all.gold.push_back({g.label, g.start_s + offset_s, g.end_s + offset_s});
  }
  run(state, long_take, true);
}
BENCHMARK(BM_AlignLongTake)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
