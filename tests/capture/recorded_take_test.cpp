// A camera recorded by swh beside a take's other recorders is placed by its own clock when the
// take is ingested: Aravis's fake camera recorded into a simulated take whose timecode is this
// moment's, then `swh ingest` and `swh session status` as an operator runs them.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "capture/aravis_source.hpp"
#include "capture/camera_clock.hpp"
#include "capture/camera_recorder.hpp"
#include "support/cameras.hpp"
#include "support/private_network.hpp"
#include "support/run_program.hpp"
#include "support/temp_folder.hpp"

namespace swh::capture {
namespace {

using namespace std::chrono_literals;
using swh::testing::ProgramResult;

class RecordedTake : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!swh::testing::only_loopback())
      GTEST_SKIP() << "not in a private network namespace: skipped";
    if (!std::filesystem::exists("/usr/share/assimp/models/BVH/01_01.bvh"))
      GTEST_SKIP() << "assimp-testmodels is absent (the simulator's skeleton): skipped";
    use_only_aravis_fake_interface();
  }
  static ProgramResult swh(std::vector<std::string> args) {
    args.insert(args.begin(), SWH_BINARY);
    return swh::testing::run_program(args);
  }
};

TEST_F(RecordedTake, IsPlacedByTheCamerasClock) {
  // The take's recorders start a second from now, by the studio's time of day.
  const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const double now_s = time_of_day_s(now_ns, local_utc_offset_s(now_ns));
  const std::string start = timecode_at(now_s + 1.0, rates::fps25).to_string();
  const std::string take = path("sim/S01_L001_T01");
  std::filesystem::create_directories(take);

  RecorderOptions options;
  options.name = "cam1";
  options.folder = take;
  CameraRecorder camera(
      [] {
        return open_aravis_camera(swh::testing::camera_by_id("Fake_1"),
                                  swh::testing::camera_settings("Mono8", 320, 240, 25));
      },
      options);
  camera.start();
  std::this_thread::sleep_for(3500ms);
  camera.stop();
  ASSERT_TRUE(camera.status().error.empty()) << camera.status().error;

  const std::string grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  ProgramResult r = swh({"simulate", "--grammar", grammar, "--out", path("sim"), "--start", start});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string store = path("store");
  r = swh({"session", "create", "day1", "--grammar", grammar, "--mocap-origin", "00:00:00:00",
           "--store", store});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = swh({"ingest", take, "--session", "day1", "--store", store, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json ingested = nlohmann::json::parse(r.out)[0];
  for (const std::string ignored : ingested["ignored"])
    EXPECT_EQ(ignored.find("frames.csv"), std::string::npos) << ignored;
  const nlohmann::json* cam = nullptr;
  for (const nlohmann::json& s : ingested["streams"])
    if (s["file"] == "cam1.mkv") cam = &s;
  ASSERT_NE(cam, nullptr) << ingested.dump(1);
  const nlohmann::json& sync = (*cam)["sync"];
  EXPECT_EQ(sync["method"].get<std::string>().rfind("camera clock of ", 0), 0u) << sync.dump();
  EXPECT_GT(sync["confidence"].get<double>(), 0.8) << sync.dump();
  EXPECT_FALSE(sync["flagged"].get<bool>()) << sync.dump();
  // The camera began about a second before the take's timecode: its first frame, fitted.
  EXPECT_NEAR(sync["offset_s"].get<double>(), -1.0, 0.2) << sync.dump();

  r = swh({"session", "status", "day1", "--store", store, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  bool shown = false;
  const nlohmann::json status = nlohmann::json::parse(r.out);
  for (const nlohmann::json& line : status["lines"])
    for (const nlohmann::json& t : line["takes"])
      for (const nlohmann::json& s : t["streams"])
        shown |=
            s["file"] == "cam1.mkv" && s["method"].get<std::string>().rfind("camera clock", 0) == 0;
  EXPECT_TRUE(shown) << r.out;
  r = swh({"store", "check", "--rehash", "--store", store, "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.out;
  // Ingesting the take again finds the frames file in the store and places the video alike.
  r = swh({"ingest", take, "--session", "day1", "--store", store, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)[0]["change"], "unchanged");
}

}  // namespace
}  // namespace swh::capture
