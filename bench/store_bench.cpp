// Ingest throughput of a simulated capture hour (issue 6; bench/capture_hour.hpp): every take of
// an hour of the tutor script — Broadcast WAV with LTC, camcorder MOV, C3D markers, BVH — read
// whole, copied into the store under its SHA-256, synced (timecode + GCC-PHAT) and registered,
// take by take, as swh-ingestd does. The files are in the page cache by then, so the figure is
// swh's own cost, not a card reader's.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <span>
#include <vector>

#include "bench/capture_hour.hpp"
#include "core/random.hpp"
#include "core/sha256.hpp"
#include "ingest/take_ingest.hpp"
#include "simulate/session.hpp"
#include "store/media_hash.hpp"
#include "store/session.hpp"

namespace {

namespace fs = std::filesystem;

void BM_IngestCaptureHour(benchmark::State& state) {
  if (!fs::exists(swh::simulate::SimulateOptions{}.skeleton)) {
    state.SkipWithError("assimp-testmodels is absent");
    return;
  }
  const double hours = swh::bench::bench_hours();
  const std::string session = swh::bench::capture_hour(hours);
  std::vector<std::string> takes;
  std::uintmax_t bytes = 0;
  double recorded_s = 0;
  for (const auto& entry : fs::directory_iterator(session)) {
    if (!entry.is_directory()) continue;
    takes.push_back(entry.path().string());
    for (const auto& file : fs::directory_iterator(entry.path())) bytes += file.file_size();
  }
  std::sort(takes.begin(), takes.end());
  const fs::path root =
      fs::temp_directory_path() / ("swh_bench_store_" + std::to_string(::getpid()));
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(root);
    swh::store::Store store =
        swh::store::Store::open(root.string(), swh::store::Store::Mode::create);
    swh::store::SessionSpec spec;
    spec.name = "bench";
    spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
    spec.mocap_origin = "00:00:00:00";
    swh::store::create_session(store, spec);
    recorded_s = 0;
    state.ResumeTiming();
    for (const std::string& take : takes) {
      swh::ingest::IngestRequest request;
      request.session = "bench";
      request.paths = {take};
      swh::ingest::IngestOutcome done = swh::ingest::ingest_take(store, request);
      benchmark::DoNotOptimize(done.take_id);
    }
    state.PauseTiming();
    swh::store::SessionStatus status = swh::store::session_status(store, "bench");
    for (const auto& line : status.lines)
      for (const auto& t : line.takes)
        for (const auto& s : t.streams)
          if (s.kind == swh::StreamKind::audio) recorded_s += s.duration_s;
    state.ResumeTiming();
  }
  fs::remove_all(root);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  state.counters["takes"] = static_cast<double>(takes.size());
  state.counters["takes_per_s"] = benchmark::Counter(static_cast<double>(takes.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
  state.counters["recorded_s"] = recorded_s;
  state.counters["x_realtime"] =
      benchmark::Counter(recorded_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_IngestCaptureHour)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Hashing 64 MiB of media, as the store does for every byte it copies in: swh's own SHA-256
// (core/sha256.hpp, kept for the game) against OpenSSL's (store/media_hash.hpp). Their ratio is
// what the ingest's hashing share fell by.
template <typename Hasher>
void hash_media(benchmark::State& state) {
  std::vector<std::uint8_t> media(64u << 20);
  swh::Random random(7);
  for (std::uint8_t& b : media) b = static_cast<std::uint8_t>(random.next());
  for (auto _ : state) {
    Hasher hasher;
    for (std::size_t at = 0; at < media.size(); at += 1u << 20)
      hasher.update(std::span(media).subspan(at, 1u << 20));
    benchmark::DoNotOptimize(hasher.finish());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(media.size()) * state.iterations());
}
void BM_HashMediaOwnSha256(benchmark::State& state) {
  hash_media<swh::Sha256>(state);
}
void BM_HashMediaOpenSsl(benchmark::State& state) {
  hash_media<swh::store::MediaHasher>(state);
}
BENCHMARK(BM_HashMediaOwnSha256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HashMediaOpenSsl)->Unit(benchmark::kMillisecond);

}  // namespace
