// A capture day with swh's own cameras: two GigE Vision fake cameras (each on its own loopback
// address, opened by it), swh-captured recording the takes the operator starts and stops with
// `swh capture`, swh-ingestd ingesting them as they are finished, `swh session status` showing
// each camera's video placed by its clock. Inside the private network namespace of
// private_network_main.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/private_network.hpp"
#include "support/run_program.hpp"
#include "support/temp_folder.hpp"

namespace {

using namespace std::chrono_literals;
using swh::testing::Program;
using swh::testing::ProgramResult;

constexpr const char* kFakeCamera = "/usr/bin/arv-fake-gv-camera-0.8";

class CaptureDay : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!swh::testing::only_loopback())
      GTEST_SKIP() << "not in a private network namespace: skipped";
    if (!std::filesystem::exists(kFakeCamera)) GTEST_SKIP() << "aravis-tools is absent: skipped";
    store_ = path("store");
  }
  ProgramResult swh(std::vector<std::string> args) const {
    args.insert(args.begin(), SWH_BINARY);
    args.insert(args.end(), {"--store", store_});
    return swh::testing::run_program(args);
  }
  nlohmann::json json_of(std::vector<std::string> args) const {
    args.push_back("--json");
    const ProgramResult r = swh(args);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 5) << r.err;
    return nlohmann::json::parse(r.out, nullptr, false);
  }
  std::string store_;
  ProgramResult r_;
};

TEST_F(CaptureDay, TwoCamerasRecordedIntoTakesThatAreIngestedAndPlacedByTheirClocks) {
  Program camera1({kFakeCamera, "-i", "127.0.0.2", "-s", "GV02"});
  Program camera2({kFakeCamera, "-i", "127.0.0.3", "-s", "GV03"});
  std::this_thread::sleep_for(500ms);
  const std::string grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  ProgramResult r = swh({"session", "create", "day1", "--grammar", grammar, "--drop-folder",
                         path("drop"), "--mocap-origin", "00:00:00:00"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = swh({"capture", "add-camera", "cam1", "-s", "day1", "--address", "127.0.0.2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("GV02"), std::string::npos) << r.out;
  r = swh({"capture", "add-camera", "cam2", "-s", "day1", "--address", "127.0.0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(
      swh({"capture", "add-camera", "cam2", "-s", "day1", "--address", "127.0.0.3"}).exit_code, 5);
  EXPECT_EQ(
      swh({"capture", "add-camera", "cam3", "-s", "day1", "--address", "127.0.0.9"}).exit_code, 3)
      << "no camera answers there";
  EXPECT_EQ(swh({"capture", "add-camera", "cam3", "-s", "day1", "--address", "127.0.0.2", "--fps",
                 "100000"})
                .exit_code,
            6)
      << "a rate the camera refuses";
  ASSERT_EQ(json_of({"capture", "cameras", "-s", "day1"}).size(), 2u);

  Program captured({SWH_CAPTURED, "--session", "day1", "--store", store_});
  Program ingestd(
      {SWH_INGESTD, "--session", "day1", "--store", store_, "--settle", "0.5", "--rescan", "1"});
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(
      swh::testing::run_program({SWH_CAPTURED, "--session", "day1", "--store", store_}).exit_code,
      5)
      << "one swh-captured a session";

  for (int take = 1; take <= 2; ++take) {
    r = swh({"capture", "start", "-s", "day1", "--line", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(swh({"capture", "start", "-s", "day1", "--line", "2"}).exit_code, 5)
        << "one take at a time";
    std::this_thread::sleep_for(3000ms);
    const nlohmann::json live = json_of({"capture", "status", "-s", "day1"});
    EXPECT_EQ(live["daemon"]["state"], "recording") << live.dump(1);
    for (const nlohmann::json& c : live["daemon"]["cameras"]) {
      EXPECT_TRUE(c["recording"].get<bool>()) << c.dump();
      EXPECT_GT(c["frames"].get<int>(), 20) << c.dump();
      EXPECT_GT(c["measured_fps"].get<double>(), 5) << c.dump();
    }
    r = swh({"capture", "stop", "-s", "day1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::this_thread::sleep_for(500ms);
  }
  EXPECT_EQ(swh({"capture", "stop", "-s", "day1"}).exit_code, 3) << "nothing is recording";

  // swh-ingestd ingests each take once its files are finished; swh-captured says it is idle
  // once it has written the take's report, which on a loaded machine may come after the ingest.
  nlohmann::json status;
  for (auto until = std::chrono::steady_clock::now() + 60s;
       std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(500ms)) {
    status = json_of({"session", "status", "day1"});
    if (status.value("takes", 0) == 2 && status["capture"].value("state", "") == "idle") break;
  }
  ASSERT_EQ(status["takes"], 2) << status.dump(1);
  for (const nlohmann::json& t : status["lines"][0]["takes"]) {
    ASSERT_EQ(t["streams"].size(), 2u) << t.dump(1);
    for (const nlohmann::json& s : t["streams"]) {
      EXPECT_EQ(s["kind"], "video");
      const std::string method = s["method"];
      EXPECT_TRUE(method.starts_with("reference: camera clock of") ||
                  method.starts_with("camera clock of"))
          << method;
      EXPECT_FALSE(s["flagged"].get<bool>()) << s.dump();
    }
  }
  EXPECT_EQ(status["capture"]["state"], "idle") << status["capture"].dump();
  const nlohmann::json recorded = json_of({"capture", "status", "-s", "day1"});
  ASSERT_EQ(recorded["takes"].size(), 2u);
  for (const nlohmann::json& t : recorded["takes"]) {
    EXPECT_FALSE(t["lost_frames"].get<bool>()) << t.dump(1);
    EXPECT_EQ(t["report"]["cameras"].size(), 2u);
  }
  EXPECT_EQ(recorded["takes"][1]["take"], "L001_T02");

  captured.signal(SIGTERM);
  ingestd.signal(SIGTERM);
  EXPECT_EQ(captured.wait().exit_code, 0);
  EXPECT_EQ(ingestd.wait().exit_code, 0);
  r = swh({"store", "check", "--rehash"});
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

// swh-captured killed mid-take (a power cut, kill -9): the file it was writing plays up to its
// last second, and when it is started again it records the rest of the take into a part of its
// own, the take flagged.
TEST_F(CaptureDay, ADaemonKilledMidTakeLosesAtMostASecond) {
  auto camera = std::make_unique<Program>(
      std::vector<std::string>{kFakeCamera, "-i", "127.0.0.2", "-s", "GV02"});
  std::this_thread::sleep_for(500ms);
  const std::string grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  ASSERT_EQ(swh({"session", "create", "day1", "--grammar", grammar, "--drop-folder", path("drop")})
                .exit_code,
            0);
  ASSERT_EQ(
      swh({"capture", "add-camera", "cam1", "-s", "day1", "--address", "127.0.0.2"}).exit_code, 0);
  auto captured = std::make_unique<Program>(
      std::vector<std::string>{SWH_CAPTURED, "--session", "day1", "--store", store_});
  ASSERT_EQ(swh({"capture", "start", "-s", "day1", "--line", "2"}).exit_code, 0);
  std::this_thread::sleep_for(3500ms);
  const nlohmann::json live = json_of({"capture", "status", "-s", "day1"});
  const int frames_then = live["daemon"]["cameras"][0].value("frames", 0);
  const double fps = live["daemon"]["cameras"][0].value("measured_fps", 0.0);
  captured->signal(SIGKILL);
  EXPECT_EQ(captured->wait().exit_code, -SIGKILL);
  captured.reset();
  const std::string first = path("drop/L002_T01/cam1.mkv");
  ASSERT_TRUE(std::filesystem::exists(first));
  r_ = swh::testing::run_program({SWH_BINARY, "probe", first, "--json"});
  ASSERT_EQ(r_.exit_code, 0) << r_.err;
  const nlohmann::json probed = nlohmann::json::parse(r_.out)[0];
  const int frames_kept = probed["streams"][0]["frames"].get<int>();
  EXPECT_GE(frames_kept, frames_then - static_cast<int>(fps) - 2)
      << "at most the last second (" << fps << " frames) lost of " << frames_then;

  // A real camera takes orders again once its dead controller's heartbeat times out (3 s);
  // Aravis's fake renews the dead one's lease whenever anyone reads the privilege register, as
  // a waiting controller does, so here the camera is restarted.
  camera.reset();
  camera = std::make_unique<Program>(
      std::vector<std::string>{kFakeCamera, "-i", "127.0.0.2", "-s", "GV02"});
  std::this_thread::sleep_for(500ms);
  captured = std::make_unique<Program>(
      std::vector<std::string>{SWH_CAPTURED, "--session", "day1", "--store", store_});
  std::this_thread::sleep_for(3000ms);
  ASSERT_EQ(swh({"capture", "stop", "-s", "day1"}).exit_code, 0);
  std::this_thread::sleep_for(1000ms);
  EXPECT_TRUE(std::filesystem::exists(path("drop/L002_T01/cam1_part2.mkv")))
      << swh::testing::slurp_file(store_ + "/logs/captured-day1.log")
      << swh::testing::slurp_file(store_ + "/logs/captured-day1.status.json");
  const nlohmann::json recorded = json_of({"capture", "status", "-s", "day1"});
  ASSERT_EQ(recorded["takes"].size(), 1u);
  EXPECT_TRUE(recorded["takes"][0]["lost_frames"].get<bool>());
  EXPECT_TRUE(recorded["takes"][0]["report"]["restarted_mid_take"].get<bool>());
  EXPECT_EQ(swh({"capture", "status", "-s", "day1"}).exit_code, 5) << "a take lost frames";
  // Both parts are ingested as the take's videos, each placed by the camera's clock.
  const ProgramResult ingested = swh({"ingest", path("drop/L002_T01"), "-s", "day1", "--json"});
  ASSERT_EQ(ingested.exit_code, 0) << ingested.err << ingested.out;
  const nlohmann::json ingest = nlohmann::json::parse(ingested.out)[0];
  EXPECT_EQ(ingest["streams"].size(), 2u);
  // With a warning of its own that says what was lost, beside the unfinished file's.
  const std::string warnings = ingest["warnings"].dump();
  EXPECT_NE(warnings.find("restarted mid-take"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("records no length"), std::string::npos) << warnings;
  captured->signal(SIGTERM);
  EXPECT_EQ(captured->wait().exit_code, 0);
}

}  // namespace
