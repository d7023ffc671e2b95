// Capture-format throughput: C3D read speed on real fixtures and on a generated 10-minute,
// 100-marker, 120 Hz take (int and float), with the peak heap the read needs relative to the
// file's size; BVH parse speed. Targets (issue 4): C3D >= 1 GB/s warm, peak <= 2x the file.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "core/file.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/ltc.hpp"

// Heap accounting for the peak-memory counter: every allocation of this program passes here.
namespace {
std::atomic<std::size_t> g_heap_now{0};
std::atomic<std::size_t> g_heap_peak{0};

void note_allocation(void* p) {
  if (p == nullptr) return;
  std::size_t now = g_heap_now += malloc_usable_size(p);
  std::size_t peak = g_heap_peak.load();
  while (now > peak && !g_heap_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

void* operator new(std::size_t size) {
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  note_allocation(p);
  return p;
}
void operator delete(void* p) noexcept {
  if (p != nullptr) g_heap_now -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  operator delete(p);
}

namespace {

using swh::formats::C3dFile;
using swh::formats::C3dProcessor;
using swh::formats::C3dStorage;

const std::string kShared = SWH_SOURCE_ROOT "/../shared/fixtures/c3d/";

// A 10-minute take of 100 markers at 120 Hz, written once per run into the temp folder.
std::string ten_minute_take(C3dStorage storage) {
  std::string path =
      (std::filesystem::temp_directory_path() /
       (storage == C3dStorage::real ? "swh_bench_10min_real.c3d" : "swh_bench_10min_int.c3d"))
          .string();
  if (std::filesystem::exists(path)) return path;
  C3dFile take;
  take.point_rate = 120;
  take.point_scale = -0.1;
  take.frame_count = 10 * 60 * 120;
  take.point_units = "mm";
  for (int m = 0; m < 100; ++m) take.point_labels.push_back("M" + std::to_string(m));
  take.point_descriptions.assign(100, "");
  std::size_t values = static_cast<std::size_t>(take.frame_count) * 100;
  take.positions.resize(values * 3);
  for (std::size_t i = 0; i < take.positions.size(); ++i)
    take.positions[i] = static_cast<float>(1000.0 * std::sin(0.0001 * static_cast<double>(i)));
  take.residuals.assign(values, 4);
  take.camera_masks.assign(values, 7);
  swh::formats::write_c3d_file(take, path, {C3dProcessor::intel, storage, 0});
  return path;
}

void read_c3d_benchmark(benchmark::State& state, const std::string& path) {
  if (!std::filesystem::exists(path)) {
    state.SkipWithError((path + " is absent").c_str());
    return;
  }
  double file_size = static_cast<double>(std::filesystem::file_size(path));
  std::size_t before = g_heap_now.load();
  g_heap_peak = before;
  for (auto _ : state) {
    C3dFile file = swh::formats::read_c3d(path);
    benchmark::DoNotOptimize(file.positions.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(file_size));
  state.counters["file_MB"] = file_size / 1e6;
  state.counters["peak_heap_per_file_byte"] =
      static_cast<double>(g_heap_peak.load() - before) / file_size;
}

// Reading take after take into one C3dFile: no new memory to fault in, so this is the decode
// itself, bounded by memory bandwidth.
void read_c3d_reusing_benchmark(benchmark::State& state, const std::string& path) {
  double file_size = static_cast<double>(std::filesystem::file_size(path));
  C3dFile file;
  swh::formats::read_c3d_into(path, file);
  for (auto _ : state) {
    swh::formats::read_c3d_into(path, file);
    benchmark::DoNotOptimize(file.positions.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(file_size));
}
void BM_C3dReadTenMinutesIntReusing(benchmark::State& state) {
  read_c3d_reusing_benchmark(state, ten_minute_take(C3dStorage::integer));
}
void BM_C3dReadTenMinutesFloatReusing(benchmark::State& state) {
  read_c3d_reusing_benchmark(state, ten_minute_take(C3dStorage::real));
}
BENCHMARK(BM_C3dReadTenMinutesIntReusing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadTenMinutesFloatReusing)->Unit(benchmark::kMillisecond);

void BM_C3dReadTenMinutesFloat(benchmark::State& state) {
  read_c3d_benchmark(state, ten_minute_take(C3dStorage::real));
}
void BM_C3dReadTenMinutesInt(benchmark::State& state) {
  read_c3d_benchmark(state, ten_minute_take(C3dStorage::integer));
}
void BM_C3dReadFacialSing(benchmark::State& state) {
  read_c3d_benchmark(state, kShared + "Facial-Sing.c3d");
}
void BM_C3dReadArtTwoPersonsInt(benchmark::State& state) {
  read_c3d_benchmark(state, kShared + "ART-Human_2persons_integer.c3d");
}
void BM_C3dReadDartSquat(benchmark::State& state) {
  read_c3d_benchmark(state, "/usr/share/doc/dart/data/c3d/squat.c3d");
}
BENCHMARK(BM_C3dReadTenMinutesFloat)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadTenMinutesInt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadFacialSing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadArtTwoPersonsInt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReadDartSquat)->Unit(benchmark::kMillisecond);

void BM_BvhParseCmu(benchmark::State& state) {
  const std::string path = "/usr/share/assimp/models/BVH/01_03.bvh";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("assimp-testmodels is absent");
    return;
  }
  std::string text = swh::read_file(path);
  for (auto _ : state) {
    swh::formats::BvhMotion motion = swh::formats::parse_bvh(text, path);
    benchmark::DoNotOptimize(motion.values.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_BvhParseCmu)->Unit(benchmark::kMillisecond);

// One minute of 29.97 DF LTC at 48 kHz, decoded with rate detection.
void BM_LtcDecodeOneMinute(benchmark::State& state) {
  std::vector<float> audio = swh::formats::encode_ltc(
      swh::Timecode::parse("10:00:00;00", swh::rates::fps29_97_df), 1798, 48000);
  for (auto _ : state) {
    swh::formats::LtcTrack track = swh::formats::decode_ltc(audio, 48000);
    benchmark::DoNotOptimize(track.frames.data());
  }
  double audio_seconds = static_cast<double>(audio.size()) / 48000.0;
  state.counters["times_real_time"] = benchmark::Counter(
      audio_seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LtcDecodeOneMinute)->Unit(benchmark::kMillisecond);

}  // namespace
