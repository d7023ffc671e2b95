// swh probe's descriptions of real capture files.
#include "formats/probe.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "formats/audio.hpp"
#include "formats/ltc.hpp"
#include "swh/error.hpp"

#include <cmath>

namespace swh::formats {
namespace {

const std::string kShared = SWH_SHARED_FIXTURES "/c3d/";

TEST(Probe, DescribesAC3dTake) {
  if (!std::filesystem::exists(kShared + "Eb015vi.c3d"))
    GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  ProbeReport r = probe_file(kShared + "Eb015vi.c3d");
  EXPECT_EQ(r.format, "C3D (DEC (VAX), int16)");
  ASSERT_EQ(r.streams.size(), 2u);
  EXPECT_EQ(r.streams[0].kind, "markers");
  EXPECT_EQ(r.streams[0].channels, 26u);
  EXPECT_DOUBLE_EQ(r.streams[0].duration_s, 9.0);
  EXPECT_EQ(r.streams[0].names[0], "RFT1");
  EXPECT_EQ(r.streams[1].kind, "analog");
  EXPECT_DOUBLE_EQ(r.streams[1].rate_hz, 200.0);
  EXPECT_FALSE(r.start_timecode.has_value());
  EXPECT_NE(r.timecode_source.find("first"), std::string::npos);
  EXPECT_TRUE(r.warnings.empty());
  bool events = false;
  for (const std::string& n : r.notes)
    events |= n.find("3 events: RIC at 2.72 s") != std::string::npos;
  EXPECT_TRUE(events);
}

TEST(Probe, FlagsADamagedFile) {
  if (!std::filesystem::exists(kShared + "bad_parameter_section.c3d"))
    GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  ProbeReport r = probe_file(kShared + "bad_parameter_section.c3d");
  ASSERT_GE(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("parameter section"), std::string::npos);
}

TEST(Probe, DescribesABvhSkeleton) {
  const std::string path = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  ProbeReport r = probe_file(path);
  EXPECT_EQ(r.format, "BVH");
  ASSERT_EQ(r.streams.size(), 1u);
  EXPECT_EQ(r.streams[0].channels, 31u);
  EXPECT_EQ(r.streams[0].frames, 2752);
  EXPECT_NEAR(r.streams[0].duration_s, 2752 * 0.0083333, 1e-9);
}

TEST(Probe, DescribesBroadcastWavTimecode) {
  const std::string bwf = SWH_SHARED_FIXTURES "/bwf/";
  if (!std::filesystem::exists(bwf + "sounddevices_A101_1.WAV"))
    GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  ProbeReport r = probe_file(bwf + "sounddevices_A101_1.WAV");
  EXPECT_EQ(r.format, "WAV (Broadcast WAV)");
  ASSERT_EQ(r.streams.size(), 1u);
  EXPECT_EQ(r.streams[0].channels, 2u);
  EXPECT_EQ(r.start_timecode, "12:39:59:00 at 23.976");
  EXPECT_NE(r.timecode_source.find("2190940753 samples since midnight"), std::string::npos);
  ProbeReport none = probe_file(bwf + "sound_grinder_pro_new_camera_bumb_1.wav");
  EXPECT_FALSE(none.start_timecode.has_value());
  EXPECT_EQ(none.timecode_source,
            "the file carries no timecode: it has neither a bext chunk nor an iXML timestamp");
}

TEST(Probe, FindsLtcOnAnAudioChannel) {
  // A recorder without bext: music on channel 1, LTC from 14:30:00:00 at 29.97 DF on channel 2.
  std::vector<float> ltc =
      encode_ltc(Timecode::parse("14:30:00;00", rates::fps29_97_df), 90, 48000);
  std::vector<float> stereo(2 * ltc.size());
  for (std::size_t i = 0; i < ltc.size(); ++i) {
    stereo[2 * i] = 0.2f * static_cast<float>(std::sin(0.05 * static_cast<double>(i)));
    stereo[2 * i + 1] = ltc[i];
  }
  std::string path = (std::filesystem::temp_directory_path() / "swh_probe_ltc.wav").string();
  BroadcastWavOptions options;
  options.channels = 2;
  write_broadcast_wav(path, stereo, options);
  ProbeReport r = probe_file(path);
  std::filesystem::remove(path);
  EXPECT_EQ(r.start_timecode, "14:30:00;00 at 29.97df");
  EXPECT_EQ(r.timecode_source, "LTC on channel 2");
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(Probe, DescribesCamcorderVideo) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg is not installed: skipped";
  std::string path = (std::filesystem::temp_directory_path() / "swh_probe_cam.dv").string();
  ASSERT_EQ(
      std::system(
          ("ffmpeg -hide_banner -loglevel error -y -f lavfi -i "
           "testsrc=size=720x480:rate=30000/1001 -t 0.5 -timecode '01:02:03;04' -target ntsc-dv '" +
           path + "'")
              .c_str()),
      0);
  ProbeReport r = probe_file(path);
  std::filesystem::remove(path);
  EXPECT_EQ(r.format, "video (dv)");
  ASSERT_FALSE(r.streams.empty());
  EXPECT_EQ(r.streams[0].kind, "video");
  EXPECT_NEAR(r.streams[0].rate_hz, 29.97, 0.01);
  EXPECT_EQ(r.start_timecode, "01:02:03;04 at 29.97df");
  EXPECT_EQ(r.timecode_source, "DV timecode pack");
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(Probe, RecognisesByContentNotName) {
  std::string path = (std::filesystem::temp_directory_path() / "swh_probe_not_c3d.c3d").string();
  std::ofstream(path) << "just some notes about the take\n";
  try {
    probe_file(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::unsupported);
    EXPECT_NE(e.hint().find("C3D"), std::string::npos);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(probe_file("/nonexistent.c3d"), Error);
}

}  // namespace
}  // namespace swh::formats
