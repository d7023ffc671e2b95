// Markers into a skeleton (motion/marker_solve.hpp) on a simulated minute: 35 Plug-in Gait
// markers at 120 Hz. Targets (issue 22): solving at 30 times the capture's pace or more on one
// core; the subject's calibration on a 60 s take in under 10 s.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "formats/point_tracks.hpp"
#include "motion/marker_solve.hpp"
#include "motion/subject_calibration.hpp"
#include "simulate/markers.hpp"
#include "simulate/motion.hpp"

namespace {

const char* kCmu = "/usr/share/assimp/models/BVH/01_01.bvh";
constexpr double kTakeSeconds = 60;

struct Take {
  swh::formats::BvhMotion skeleton;
  swh::motion::MarkerFrames frames;
};

const Take& simulated_minute() {
  static const Take take = [] {
    Take t;
    t.skeleton = swh::formats::read_bvh(kCmu);
    std::vector<swh::simulate::PhraseCue> phrases;
    for (double s = 0.6; s + 1.2 < kTakeSeconds; s += 1.7)
      phrases.push_back({s, s + 1.2, s + 0.6, "key" + std::to_string(phrases.size()), {}});
    const auto motion = swh::simulate::perform_gestures(t.skeleton, kTakeSeconds, phrases, 9);
    t.frames = swh::motion::marker_frames(
        swh::formats::point_tracks(swh::simulate::place_markers(motion.bvh, 1, 9).c3d),
        swh::motion::plug_in_gait_full_body());
    return t;
  }();
  return take;
}

void BM_CalibrateSubjectOnAMinute(benchmark::State& state) {
  if (!std::filesystem::exists(kCmu)) return state.SkipWithError("assimp-testmodels is absent");
  const Take& take = simulated_minute();
  double rms = 0;
  for (auto _ : state)
    rms = swh::motion::calibrate_subject(take.skeleton, swh::motion::plug_in_gait_full_body(),
                                         take.frames)
              .rms_mm;
  state.counters["rms_mm"] = rms;
}
BENCHMARK(BM_CalibrateSubjectOnAMinute)->Unit(benchmark::kSecond)->Iterations(3);

void BM_SolveAMinute(benchmark::State& state) {
  if (!std::filesystem::exists(kCmu)) return state.SkipWithError("assimp-testmodels is absent");
  const Take& take = simulated_minute();
  const swh::motion::Calibration calibration = swh::motion::calibrate_subject(
      take.skeleton, swh::motion::plug_in_gait_full_body(), take.frames);
  double rms = 0;
  for (auto _ : state)
    rms = swh::motion::solve_take(calibration.subject, take.skeleton, take.frames).rms_mm;
  state.counters["rms_mm"] = rms;
  // Seconds of capture solved per second of solving.
  state.counters["capture_pace"] = benchmark::Counter(
      kTakeSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SolveAMinute)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
