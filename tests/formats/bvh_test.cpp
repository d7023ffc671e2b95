// BVH: the CMU and boxing captures of Debian's assimp-testmodels, round trips, and malformed
// input with line and column (forward kinematics: tests/motion/).
#include "formats/bvh.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "swh/error.hpp"

namespace swh::formats {
namespace {

const std::string kAssimp = "/usr/share/assimp/models/BVH/";

#define REQUIRE_FILE(path)            \
  if (!std::filesystem::exists(path)) \
  GTEST_SKIP() << (path) << " is absent (Debian's assimp-testmodels): skipped"

std::size_t count_end_sites(const BvhMotion& m) {
  return static_cast<std::size_t>(std::count_if(m.joints.begin(), m.joints.end(),
                                                [](const BvhJoint& j) { return j.end_site; }));
}

TEST(Bvh, CmuAndBoxingCaptures) {
  REQUIRE_FILE(kAssimp + "01_01.bvh");
  struct Expect {
    const char* file;
    std::size_t joints, end_sites, frames;
    double fps;
  };
  for (Expect e : {Expect{"01_01.bvh", 31, 7, 2752, 120}, Expect{"01_03.bvh", 31, 7, 4511, 120},
                   Expect{"Boxing_Toes.bvh", 21, 5, 3070, 100}}) {
    BvhMotion m = read_bvh(kAssimp + e.file);
    EXPECT_EQ(m.joints.size() - count_end_sites(m), e.joints) << e.file;
    EXPECT_EQ(count_end_sites(m), e.end_sites) << e.file;
    EXPECT_EQ(m.frame_count, e.frames) << e.file;
    EXPECT_NEAR(m.frame_rate(), e.fps, 0.01) << e.file;
    EXPECT_EQ(m.joints[0].name, "Hips");
    EXPECT_EQ(m.joints[0].channels.size(), 6u);
    EXPECT_EQ(m.values.size(), m.frame_count * m.channel_count);
  }
  BvhMotion boxing = read_bvh(kAssimp + "Boxing_Toes.bvh");
  // Its header says 3069 frames, one fewer than it holds.
  ASSERT_EQ(boxing.warnings.size(), 1u);
  EXPECT_NE(boxing.warnings[0].find("'Frames: 3069' but the file holds 3070"), std::string::npos);
  EXPECT_EQ(boxing.joints[1].channels,
            (std::vector<BvhChannel>{BvhChannel::z_rotation, BvhChannel::x_rotation,
                                     BvhChannel::y_rotation}));
}

TEST(Bvh, RoundTripIsExact) {
  REQUIRE_FILE(kAssimp + "Boxing_Toes.bvh");
  BvhMotion m = read_bvh(kAssimp + "Boxing_Toes.bvh");
  BvhMotion again = parse_bvh(write_bvh(m), "again");
  ASSERT_EQ(again.joints.size(), m.joints.size());
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    EXPECT_EQ(again.joints[j].name, m.joints[j].name);
    EXPECT_EQ(again.joints[j].parent, m.joints[j].parent);
    EXPECT_EQ(again.joints[j].offset, m.joints[j].offset);
    EXPECT_EQ(again.joints[j].channels, m.joints[j].channels);
  }
  EXPECT_EQ(again.values, m.values);
  EXPECT_EQ(again.frame_time_s, m.frame_time_s);
  EXPECT_EQ(write_bvh(again), write_bvh(m));
}

struct BadBvh {
  const char* name;
  const char* text;
  int line, column;
  const char* says;
  friend void PrintTo(const BadBvh& row, std::ostream* out) { *out << row.name; }
};

class BvhMalformed : public ::testing::TestWithParam<BadBvh> {};

TEST_P(BvhMalformed, NamesLineAndColumn) {
  const BadBvh& row = GetParam();
  try {
    parse_bvh(row.text, "bad.bvh");
    ADD_FAILURE() << row.name << " was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error) << e.what();
    EXPECT_EQ(e.where().source, "bad.bvh");
    EXPECT_EQ(e.where().line, row.line) << e.what();
    EXPECT_EQ(e.where().column, row.column) << e.what();
    EXPECT_NE(e.message().find(row.says), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rows, BvhMalformed,
    ::testing::Values(
        BadBvh{"not bvh", "hello", 1, 1, "expected 'HIERARCHY'"},
        BadBvh{"no root", "HIERARCHY\nMOTION\n", 2, 1, "expected ROOT"},
        BadBvh{"bad channel", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 1 Wrotation\n}\n",
               5, 13, "'Wrotation' is not a channel"},
        BadBvh{"too many channels", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 9\n}\n", 5,
               11, "at most 6"},
        BadBvh{"unclosed", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n", 5, 1,
               "found 'the end of the file'"},
        BadBvh{"bad offset", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 x 0\n}\n", 4, 11,
               "expected a number for an OFFSET"},
        BadBvh{"values past the last frame",
               "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition "
               "Zposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n4 5\n",
               11, 1, "frame 2 has 2 of its 3 values"},
        BadBvh{"no frame at all",
               "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition "
               "Zposition\n}\nMOTION\nFrames: 3\nFrame Time: 0.1\n1 2\n",
               11, 1, "'Frames: 3' but the file holds none"},
        BadBvh{"stray value",
               "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition "
               "Zposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4\n",
               10, 7, "frame 2 has 1 of its 3 values"},
        BadBvh{"garbage value",
               "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition "
               "Zposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 two 3\n",
               10, 3, "expected a number in frame 1"},
        BadBvh{"zero frame time",
               "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 0\n", 8,
               13, "is not positive"}),
    [](const ::testing::TestParamInfo<BadBvh>& row) {
      std::string name = row.param.name;
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

// A file cut short, between frames or inside one, as a recorder that stopped leaves it: its
// whole frames are read, and it says how many are missing.
TEST(Bvh, AShortFileIsReadAsFarAsItGoes) {
  const std::string head =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition "
      "Zposition\n}\nMOTION\nFrames: 4\nFrame Time: 0.1\n1 2 3\n4 5 6\n";
  for (const std::string& tail : {std::string(), std::string("7 8\n")}) {
    const BvhMotion m = parse_bvh(head + tail, "short.bvh");
    EXPECT_EQ(m.frame_count, 2u);
    EXPECT_EQ(m.missing_frames, 2u);
    EXPECT_EQ(m.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
    ASSERT_FALSE(m.warnings.empty());
    EXPECT_NE(m.warnings.back().find("short by 2"), std::string::npos) << m.warnings.back();
  }
}

}  // namespace
}  // namespace swh::formats
