// Timecode conversion throughput: LTC decoding and sync label every frame of every stream.
#include <benchmark/benchmark.h>

#include "core/media_time.hpp"
#include "core/timecode.hpp"

namespace {

void BM_FrameCountToDropFrameLabel(benchmark::State& state) {
  std::int64_t n = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(swh::Timecode::from_frame_count(n, swh::rates::fps29_97_df));
    n = (n + 7919) % 2589408;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameCountToDropFrameLabel);

void BM_DropFrameLabelToFrameCount(benchmark::State& state) {
  swh::Timecode tc = swh::Timecode::parse("13:27:41;17", swh::rates::fps29_97_df);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tc.frame_count());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DropFrameLabelToFrameCount);

void BM_ParseTimecode(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(swh::Timecode::parse("13:27:41;17", swh::rates::fps29_97_df));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ParseTimecode);

void BM_FormatTimecode(benchmark::State& state) {
  swh::Timecode tc = swh::Timecode::parse("13:27:41;17", swh::rates::fps29_97_df);
  for (auto _ : state) benchmark::DoNotOptimize(tc.to_string());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FormatTimecode);

void BM_FirstSampleOfNtscFrame(benchmark::State& state) {
  std::int64_t n = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(swh::first_sample_of_frame(n, swh::rates::fps29_97_ndf, 48000));
    ++n;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FirstSampleOfNtscFrame);

}  // namespace
