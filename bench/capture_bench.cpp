// Recording Aravis's GigE Vision fake camera (arv-fake-gv-camera-0.8, over UDP on loopback) at
// 2048x2048 Mono8 and 30 fps, as swh-captured does: frames delivered and whole, CPU per
// camera, MB/s written, and the arrival jitter the camera clock measured. Inside a network
// namespace of the program's own (tests/support/private_network.hpp). SWH_BENCH_SECONDS sets
// how long each camera records (default 60; the figure is for 600).
//
// BM_KillCapturedMidTake: swh-captured killed with SIGKILL at a random moment of a take, 20
// times: each file it was writing must still be read (swh probe, ffprobe), the frames lost at
// its end counted in seconds, and the take, finished by the next swh-captured, ingested with a
// warning.
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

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

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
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
  int clocked = 0;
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
    clocked = 0;
    for (int c = 0; c < cameras; ++c) {
      const swh::capture::RecorderStatus s = recorders[static_cast<std::size_t>(c)]->status();
      frames += s.frames;
      incomplete += s.frames_incomplete;
      lost_frames += s.frames_lost;
      bytes += s.bytes_written;
      const std::string sidecar = (root / ("cam" + std::to_string(c + 1) + ".frames.csv")).string();
      const swh::capture::FrameSidecar f =
          swh::capture::parse_sidecar(swh::testing::slurp_file(sidecar), sidecar).sidecar;
      // A take without one whole frame (every frame lost packets) has no camera clock.
      if (!f.clock_samples().empty()) jitter_s = std::max(jitter_s, f.fit_clock(sidecar).jitter_s);
      clocked += f.clock_samples().empty() ? 0 : 1;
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
  state.counters["jitter_ms"] = clocked ? jitter_s * 1e3 : -1;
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

swh::testing::ProgramResult swh_command(std::vector<std::string> args, const std::string& store) {
  args.insert(args.begin(), SWH_BINARY);
  args.insert(args.end(), {"--store", store});
  return swh::testing::run_program(args);
}

std::unique_ptr<swh::testing::Program> fake_camera() {
  auto camera = std::make_unique<swh::testing::Program>(
      std::vector<std::string>{kFakeCamera, "-i", "127.0.0.2", "-s", "GV02"});
  std::this_thread::sleep_for(500ms);
  return camera;
}

std::unique_ptr<swh::testing::Program> captured(const std::string& store) {
  return std::make_unique<swh::testing::Program>(
      std::vector<std::string>{SWH_CAPTURED, "--session", "day1", "--store", store});
}

// A take stopped in the catalog, as `swh capture status` lists it.
bool take_stopped(const std::string& store, std::size_t takes) {
  const swh::testing::ProgramResult r =
      swh_command({"capture", "status", "-s", "day1", "--json"}, store);
  const nlohmann::json status = nlohmann::json::parse(r.out, nullptr, false);
  return status.is_object() && status["takes"].size() == takes &&
         !status["takes"].back()["stopped_at"].get<std::string>().empty();
}

void BM_KillCapturedMidTake(benchmark::State& state) {
  if (!swh::testing::only_loopback() || !fs::exists(kFakeCamera)) {
    state.SkipWithError("needs a private network namespace and aravis-tools");
    return;
  }
  constexpr int kKills = 20;
  const fs::path root =
      fs::temp_directory_path() / ("swh_kill_bench_" + std::to_string(::getpid()));
  const std::string store = (root / "store").string(), drop = (root / "drop").string();
  std::mt19937_64 rng(20261217);
  int readable = 0, ingested_with_warning = 0, kills = 0;
  double lost_max_s = 0, lost_sum_s = 0;
  for (auto _ : state) {
    fs::remove_all(root);
    fs::create_directories(root);
    swh_command({"session", "create", "day1", "--grammar",
                 SWH_PROJECT_FIXTURES "/grammars/tutor.grammar", "--drop-folder", drop},
                store);
    auto camera = fake_camera();
    swh_command({"capture", "add-camera", "cam1", "-s", "day1", "--address", "127.0.0.2"}, store);
    auto daemon = captured(store);
    for (int k = 0; k < kKills; ++k) {
      const int line = 1 + k % 4, take = 1 + k / 4;
      swh_command({"capture", "start", "-s", "day1", "--line", std::to_string(line)}, store);
      // The first frame comes within a second of the start; kills fall 1.5–5 s into the take.
      std::this_thread::sleep_for(std::chrono::milliseconds(1500 + rng() % 3500));
      const std::int64_t killed_at = realtime_ns();
      daemon->signal(SIGKILL);
      daemon->wait();
      ++kills;
      char folder[32];
      std::snprintf(folder, sizeof folder, "L%03d_T%02d", line, take);
      const fs::path take_folder = fs::path(drop) / folder;
      const std::string file = (take_folder / "cam1.mkv").string();
      const swh::testing::ProgramResult probed =
          swh::testing::run_program({SWH_BINARY, "probe", file, "--json"});
      const swh::testing::ProgramResult ffprobed =
          swh::testing::run_program({"/usr/bin/ffprobe", "-v", "error", file});
      const nlohmann::json info = nlohmann::json::parse(probed.out, nullptr, false);
      if (probed.exit_code == 0 && ffprobed.exit_code == 0 && info.is_array()) {
        ++readable;
        // The file's last frame, by the time the recorder stamped it in the frames file.
        const auto kept = info[0]["streams"][0].value("frames", std::int64_t{0});
        const std::string sidecar = (take_folder / "cam1.frames.csv").string();
        const swh::capture::FrameSidecar f =
            swh::capture::parse_sidecar(swh::testing::slurp_file(sidecar), sidecar).sidecar;
        const std::int64_t last_ns =
            f.frames.empty() ? 0
            : kept > 0 && static_cast<std::size_t>(kept) <= f.frames.size()
                ? f.frames[static_cast<std::size_t>(kept - 1)].host_ns
                : f.frames.front().host_ns +
                      static_cast<std::int64_t>(static_cast<double>(kept - 1) / 30 * 1e9);
        const double lost_s = last_ns ? static_cast<double>(killed_at - last_ns) * 1e-9 : 1e9;
        lost_max_s = std::max(lost_max_s, lost_s);
        lost_sum_s += lost_s;
      }
      // A real camera takes orders again once its dead controller's heartbeat times out;
      // Aravis's fake never lets it go (capture_daemon_test.cpp), so it is restarted.
      camera.reset();
      camera = fake_camera();
      daemon = captured(store);
      std::this_thread::sleep_for(1500ms);
      swh_command({"capture", "stop", "-s", "day1"}, store);
      for (int wait = 0; wait < 100 && !take_stopped(store, static_cast<std::size_t>(k + 1));
           ++wait)
        std::this_thread::sleep_for(100ms);
      const swh::testing::ProgramResult ingest =
          swh_command({"ingest", take_folder.string(), "-s", "day1", "--json"}, store);
      const nlohmann::json ingested = nlohmann::json::parse(ingest.out, nullptr, false);
      if (ingest.exit_code == 0 && ingested.is_array() &&
          ingested[0]["warnings"].dump().find("restarted mid-take") != std::string::npos)
        ++ingested_with_warning;
    }
    daemon->signal(SIGTERM);
    daemon->wait();
  }
  fs::remove_all(root);
  state.counters["kills"] = kills;
  state.counters["files_readable"] = readable;
  state.counters["lost_max_s"] = lost_max_s;
  state.counters["lost_mean_s"] = readable ? lost_sum_s / readable : 0;
  state.counters["ingested_with_warning"] = ingested_with_warning;
}
BENCHMARK(BM_KillCapturedMidTake)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  swh::testing::enter_private_network(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
