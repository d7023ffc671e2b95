// Camcorder video made here with ffmpeg: a QuickTime tmcd track, DV PAL and NTSC drop-frame
// with a timecode pack in every frame, the video's own audio, and frames with their times.
#include "formats/video.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "swh/error.hpp"

namespace swh::formats {
namespace {

class Video : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) return;
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("swh_video_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    auto make = [](const std::string& args, const std::string& name) {
      std::string command =
          "ffmpeg -hide_banner -loglevel error -y " + args + " '" + (*dir_ / name).string() + "'";
      EXPECT_EQ(std::system(command.c_str()), 0) << command;
    };
    make(
        "-f lavfi -i testsrc=size=160x120:rate=25 -f lavfi -i sine=frequency=440:sample_rate=48000 "
        "-t 2 -timecode 10:00:00:00 -c:v mpeg4 -c:a pcm_s16le",
        "tmcd.mov");
    make(
        "-f lavfi -i testsrc=size=720x576:rate=25 -f lavfi -i "
        "sine=frequency=1000:sample_rate=48000 -t 1 -timecode 22:59:59:20 -target pal-dv",
        "pal.dv");
    make(
        "-f lavfi -i testsrc=size=720x480:rate=30000/1001 -t 1 -timecode '00:00:59;20' -target "
        "ntsc-dv",
        "ntsc.dv");
    make("-f lavfi -i testsrc=size=160x120:rate=30 -t 1 -c:v mpeg4", "plain.mp4");
    // A container tag in Latin-1 (a "·" for the ':' of 10:00:00:00), as a camera's software
    // might write it.
    make(
        "-f lavfi -i testsrc=size=160x120:rate=25 -t 1 -c:v mpeg4 -metadata "
        "'timecode=10:00:00\xb7"
        "00'",
        "latin1-tag.mkv");
  }
  static void TearDownTestSuite() {
    if (dir_) std::filesystem::remove_all(*dir_);
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (dir_ == nullptr) GTEST_SKIP() << "ffmpeg is not installed: skipped";
  }
  static std::string file(const std::string& name) { return (*dir_ / name).string(); }
  static std::filesystem::path* dir_;
};
std::filesystem::path* Video::dir_ = nullptr;

TEST_F(Video, QuickTimeTimecodeTrack) {
  VideoInfo info = read_video_info(file("tmcd.mov"));
  ASSERT_TRUE(info.video.has_value());
  EXPECT_EQ(info.video->width, 160);
  EXPECT_EQ(info.video->frame_rate, Rational::of(25));
  EXPECT_EQ(info.video->frames, 50);
  EXPECT_EQ(info.timecode_origin, "tmcd track");
  ASSERT_TRUE(info.start_timecode().has_value()) << info.timecode_problem();
  EXPECT_EQ(info.start_timecode()->to_string(), "10:00:00:00");
  ASSERT_TRUE(info.audio.has_value());
  EXPECT_EQ(info.audio->sample_rate, 48000);
}

TEST_F(Video, DvPacksInEveryFrameAcrossMidnightAndDroppedLabels) {
  VideoInfo pal = read_video_info(file("pal.dv"));
  EXPECT_EQ(pal.timecode_origin, "DV timecode pack");
  EXPECT_EQ(pal.start_timecode()->to_string(), "22:59:59:20");
  DvTimecodes pal_frames = read_dv_timecodes(file("pal.dv"));
  ASSERT_EQ(pal_frames.frames.size(), 25u);
  EXPECT_EQ(pal_frames.missing, 0u);
  for (std::size_t i = 0; i < pal_frames.frames.size(); ++i) {
    EXPECT_EQ(pal_frames.frames[i], add_frames(pal_frames.frames[0], static_cast<std::int64_t>(i)))
        << i;
  }
  EXPECT_EQ(pal_frames.frames[5].to_string(), "23:00:00:00");
  // NTSC drop-frame: from 00:00:59;29 the next label is 00:01:00;02.
  DvTimecodes ntsc = read_dv_timecodes(file("ntsc.dv"));
  ASSERT_EQ(ntsc.frames.size(), 30u);
  EXPECT_TRUE(ntsc.frames[0].rate.drop_frame);
  EXPECT_EQ(ntsc.frames[9].to_string(), "00:00:59;29");
  EXPECT_EQ(ntsc.frames[10].to_string(), "00:01:00;02");
  for (std::size_t i = 0; i < ntsc.frames.size(); ++i)
    EXPECT_EQ(ntsc.frames[i], add_frames(ntsc.frames[0], static_cast<std::int64_t>(i)));
  EXPECT_THROW(read_dv_timecodes(file("tmcd.mov")), Error);
}

TEST_F(Video, OwnAudioTrackForSync) {
  VideoAudio audio = read_video_audio(file("tmcd.mov"));
  EXPECT_EQ(audio.sample_rate, 48000);
  ASSERT_NEAR(static_cast<double>(audio.mono.size()), 96000.0, 1024.0);
  // ffmpeg's sine source has an amplitude of 1/8; the decoded track keeps it and its pitch.
  float peak = 0;
  std::size_t crossings = 0;
  for (std::size_t i = 1; i < audio.mono.size(); ++i) {
    peak = std::max(peak, std::fabs(audio.mono[i]));
    crossings += (audio.mono[i - 1] < 0) != (audio.mono[i] < 0);
  }
  EXPECT_NEAR(peak, 0.125, 0.01);
  EXPECT_NEAR(
      static_cast<double>(crossings) / 2.0 / (static_cast<double>(audio.mono.size()) / 48000.0),
      440.0, 2.0);
  EXPECT_THROW(read_video_audio(file("plain.mp4")), Error);
}

TEST_F(Video, FramesComeWithFrameAccurateTimes) {
  for (auto [name, fps] : {std::pair{"tmcd.mov", 25.0}, std::pair{"ntsc.dv", 30000.0 / 1001.0}}) {
    VideoFrameReader reader(file(name));
    cv::Mat frame;
    double time = 0;
    std::int64_t count = 0;
    while (reader.next(frame, time)) {
      EXPECT_NEAR(time, static_cast<double>(count) / fps, 0.0005) << name << " frame " << count;
      ++count;
    }
    EXPECT_EQ(count, reader.index());
    EXPECT_GE(count, 25) << name;
    EXPECT_FALSE(frame.empty() && count == 0);
  }
}

TEST_F(Video, ATagThatIsNotUtf8IsReadAsWindows1252WithAWarning) {
  const VideoInfo info = read_video_info(file("latin1-tag.mkv"));
  EXPECT_EQ(info.timecode_text, "10:00:00·00");
  EXPECT_EQ(info.timecode_origin, "container tag");
  ASSERT_EQ(info.warnings.size(), 1u);
  EXPECT_NE(info.warnings[0].find("not UTF-8"), std::string::npos) << info.warnings[0];
  EXPECT_FALSE(info.start_timecode().has_value());
  EXPECT_NE(info.timecode_problem().find("10:00:00·00"), std::string::npos)
      << info.timecode_problem();
}

TEST_F(Video, NoTimecodeAndNotAVideo) {
  VideoInfo plain = read_video_info(file("plain.mp4"));
  EXPECT_FALSE(plain.start_timecode().has_value());
  EXPECT_EQ(plain.timecode_problem(),
            "the file records no timecode: no tmcd track, no timecode tag, no DV timecode pack");
  std::string notes = file("notes.mov");
  std::ofstream(notes) << "not a video";
  EXPECT_THROW(read_video_info(notes), Error);
  EXPECT_THROW(read_video_info(file("absent.mov")), Error);
  EXPECT_THROW(VideoFrameReader(file("absent.mov")), Error);
}

}  // namespace
}  // namespace swh::formats
