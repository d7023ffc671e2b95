// The nightly build of the unit database (issue 9) from a simulated capture hour (bench/
// capture_hour.hpp): every take ingested, aligned, proposed and confirmed by the automatic
// analyst once, that store kept under the build folder; the benchmark is the build itself —
// each take's speech, pitch and motion read again, every phrase cut into a sound and a motion
// unit, the file written beside the old one and swapped in.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "bench/capture_hour.hpp"
#include "bench/reviewed_store.hpp"
#include "store/session.hpp"
#include "units/unit_build.hpp"

namespace {

namespace fs = std::filesystem;

void BM_BuildUnitDatabaseCaptureHour(benchmark::State& state) {
  if (!fs::exists(swh::simulate::SimulateOptions{}.skeleton)) {
    state.SkipWithError("assimp-testmodels is absent");
    return;
  }
  const double hours = swh::bench::bench_hours();
  swh::store::Store store =
      swh::store::Store::open(swh::bench::reviewed_store("capture-" + std::to_string(hours) + "h",
                                                         swh::bench::capture_hour(hours)),
                              swh::store::Store::Mode::read_only);
  swh::units::UnitBuildOptions o;
  o.out = (fs::path(SWH_BENCH_DATA) / "units.sqlite").string();
  swh::units::UnitBuildReport report;
  for (auto _ : state) report = swh::units::build_unit_database(store, o);
  double recorded_s = 0;
  std::size_t takes = 0;
  const swh::store::SessionRecord session = swh::store::require_session(store, "bench");
  for (const swh::store::TakeRecord& take : store.catalog().takes().latest_versions(session.id)) {
    ++takes;
    for (const swh::store::StreamRecord& s : store.catalog().streams().of_take(take.id))
      if (s.kind == swh::StreamKind::audio) recorded_s += s.duration_s;
  }
  state.counters["takes"] = static_cast<double>(takes);
  state.counters["recorded_s"] = recorded_s;
  state.counters["sound_units"] = static_cast<double>(report.info.sound_units);
  state.counters["motion_units"] = static_cast<double>(report.info.motion_units);
  state.counters["left_out"] = static_cast<double>(report.takes_left_out);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(o.out)) / 1e6;
  state.counters["x_realtime"] =
      benchmark::Counter(recorded_s, benchmark::Counter::kIsIterationInvariantRate);
  fs::remove(o.out);
}
BENCHMARK(BM_BuildUnitDatabaseCaptureHour)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
