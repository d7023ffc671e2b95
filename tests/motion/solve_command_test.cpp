// `swh solve` on a simulated take's C3D: the BVH it writes, what it prints, and its exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "simulate/markers.hpp"
#include "simulate/motion.hpp"
#include "support/run_program.hpp"
#include "support/temp_folder.hpp"

namespace {

using swh::testing::ProgramResult;
using swh::testing::run_program;

const std::string kCmu = "/usr/share/assimp/models/BVH/01_01.bvh";

class SolveCommand : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!std::filesystem::exists(kCmu)) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    const swh::formats::BvhMotion skeleton = swh::formats::read_bvh(kCmu);
    const auto motion =
        swh::simulate::perform_gestures(skeleton, 4, {{0.5, 2.5, 1.5, "k", {"contrast"}}}, 5);
    markers_ = swh::simulate::place_markers(motion.bvh, 1, 5).c3d;
    swh::formats::write_c3d_file(markers_, path("take.c3d"));
  }
  swh::formats::C3dFile markers_;
};

TEST_F(SolveCommand, WritesTheSkeletonBesideTheTakeAndSaysHowWellItFits) {
  ProgramResult r = run_program(
      {SWH_BINARY, "solve", path("take.c3d"), "--json", "--residuals", path("take.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["out"], path("take.solved.bvh"));
  EXPECT_LT(j["solve"]["rms_mm"].get<double>(), 1.5);
  EXPECT_EQ(j["solve"]["frames"], markers_.frame_count);
  EXPECT_EQ(j["solve"]["markers"].size(), 35u);
  EXPECT_EQ(j["marker_set"], "Plug-in Gait full body");
  const swh::formats::BvhMotion solved = swh::formats::read_bvh(path("take.solved.bvh"));
  EXPECT_EQ(solved.frame_count, static_cast<std::size_t>(markers_.frame_count));
  EXPECT_NEAR(solved.frame_rate(), 120, 1e-6);
  EXPECT_EQ(solved.joints.size(), swh::formats::read_bvh(kCmu).joints.size());
  const std::string csv = swh::testing::slurp_file(path("take.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "frame,time_s,markers_seen,rms_mm,confidence");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), markers_.frame_count + 1);

  r = run_program({SWH_BINARY, "solve", path("take.c3d"), "--out", path("other.bvh")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("calibrated on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LeftArm          -> LeftForeArm"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(path("other.bvh")));
}

TEST_F(SolveCommand, ErrorsHaveExitCodes) {
  // Markers the set needs, missing from the take: named.
  swh::formats::C3dFile renamed = markers_;
  renamed.point_labels[0] = "FOREHEAD";
  swh::formats::write_c3d_file(renamed, path("renamed.c3d"));
  ProgramResult r = run_program({SWH_BINARY, "solve", path("renamed.c3d")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("LFHD"), std::string::npos) << r.err;
  EXPECT_EQ(run_program({SWH_BINARY, "solve", path("absent.c3d")}).exit_code, 3);
  r = run_program({SWH_BINARY, "solve", path("take.c3d"), "--marker-set",
                   write("bad.markers", "LFHD Head 0\n")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("line 1"), std::string::npos) << r.err;
  EXPECT_EQ(run_program({SWH_BINARY, "solve", path("take.c3d"), "--up", "x"}).exit_code, 2);
  r = run_program({SWH_BINARY, "solve", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Examples"), std::string::npos);
}

}  // namespace
