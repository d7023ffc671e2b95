// Recording Aravis's GigE Vision fake camera (arv-fake-gv-camera-0.8, over UDP on loopback) at
// 2048x2048 Mono8 and 30 fps, as swh-captured does: frames delivered and whole, CPU per
// camera, MB/s written, and the arrival jitter the camera clock measured. Inside a network
// namespace of the program's own (tests/support/private_network.hpp). SWH_BENCH_SECONDS sets
// how long each camera records (default 60; the figure is for 600).
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

#include "capture/aravis_source.hpp"
#include "capture/camera_recorder.hpp"
#include "capture/frame_sidecar.hpp"
#include "support/cameras.hpp"
#include "support/private_network.hpp"
#include "support/run_program.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr const char* kFakeCamera = "/usr/bin/arv-fake-gv-camera-0.8";

double bench_seconds() {
  const char* seconds = std::getenv("SWH_BENCH_SECONDS");
  return seconds ? std::atof(seconds) : 60.0;
}

double cpu_seconds() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Records `cameras` fake cameras (at 127.0.0.2, .3, ...) for the bench's seconds, each losing
// `lost` packets per thousand.
void record_fake_cameras(benchmark::State& state, int cameras, int lost) {
  if (!swh::testing::only_loopback() || !fs::exists(kFakeCamera)) {
    state.SkipWithError("needs a private network namespace and aravis-tools");
    return;
  }
  const fs::path root =
      fs::temp_directory_path() / ("swh_capture_bench_" + std::to_string(::getpid()));
  std::uint64_t frames = 0, incomplete = 0, lost_frames = 0, bytes = 0, expected = 0;
  double jitter_s = 0, cpu_s = 0, seconds = 0;
  for (auto _ : state) {
    fs::remove_all(root);
    fs::create_directories(root);
    std::vector<std::unique_ptr<swh::testing::Program>> fakes;
    std::vector<std::unique_ptr<swh::capture::CameraRecorder>> recorders;
    for (int c = 0; c < cameras; ++c) {
      const std::string address = "127.0.0." + std::to_string(2 + c);
      fakes.push_back(std::make_unique<swh::testing::Program>(
          std::vector<std::string>{kFakeCamera, "-i", address, "-s", "GV0" + std::to_string(c + 1),
                                   "-r", std::to_string(lost)}));
    }
    std::this_thread::sleep_for(500ms);
    for (int c = 0; c < cameras; ++c) {
      const swh::capture::CameraAddress at =
          swh::testing::camera_at("127.0.0." + std::to_string(2 + c));
      const swh::capture::CameraSettings settings =
          swh::testing::camera_settings("Mono8", 2048, 2048, 30);
      swh::capture::RecorderOptions o;
      o.name = "cam" + std::to_string(c + 1);
      o.folder = root.string();
      recorders.push_back(std::make_unique<swh::capture::CameraRecorder>(
          [at, settings] { return swh::capture::open_aravis_camera(at, settings); }, o));
    }
    const double cpu_before = cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    for (auto& r : recorders) r->start();
    std::this_thread::sleep_for(std::chrono::duration<double>(bench_seconds()));
    for (auto& r : recorders) r->stop();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu_s = cpu_seconds() - cpu_before;
    frames = incomplete = lost_frames = bytes = 0;
    jitter_s = 0;
    for (int c = 0; c < cameras; ++c) {
      const swh::capture::RecorderStatus s = recorders[static_cast<std::size_t>(c)]->status();
      frames += s.frames;
      incomplete += s.frames_incomplete;
      lost_frames += s.frames_lost;
      bytes += s.bytes_written;
      const std::string sidecar = (root / ("cam" + std::to_string(c + 1) + ".frames.csv")).string();
      const swh::capture::FrameSidecar f =
          swh::capture::parse_sidecar(slurp(sidecar), sidecar).sidecar;
      jitter_s = std::max(jitter_s, f.fit_clock(sidecar).jitter_s);
      if (!f.frames.empty()) expected += f.frames.back().frame_id - f.frames.front().frame_id + 1;
    }
  }
  fs::remove_all(root);
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["delivered_pct"] =
      expected ? 100.0 * static_cast<double>(frames) / static_cast<double>(expected) : 0;
  state.counters["whole_pct"] =
      frames ? 100.0 * static_cast<double>(frames - incomplete) / static_cast<double>(frames) : 0;
  state.counters["frames_lost"] = static_cast<double>(lost_frames);
  state.counters["cpu_per_camera_pct"] = 100.0 * cpu_s / seconds / cameras;
  state.counters["MB_per_s_written"] = static_cast<double>(bytes) / seconds / 1e6;
  state.counters["jitter_ms"] = jitter_s * 1e3;
}

void BM_RecordFakeGigECamera(benchmark::State& state) {
  record_fake_cameras(state, 1, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_RecordFakeGigECamera)
    ->Arg(0)
    ->Arg(10)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void BM_RecordTwoFakeGigECameras(benchmark::State& state) {
  record_fake_cameras(state, 2, 0);
}
BENCHMARK(BM_RecordTwoFakeGigECameras)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  swh::testing::enter_private_network(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
