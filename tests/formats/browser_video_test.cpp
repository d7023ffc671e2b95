// A video as the studio's pages play it: VP8 in WebM, scaled down, every frame at its own time
// (a camera's dropped frames filled by the frame before), so that a time in the copy is the
// same time in the source.
#include "formats/browser_video.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/core.hpp>

#include "formats/camera_file_writer.hpp"
#include "formats/video.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

constexpr int kWidth = 960, kHeight = 540;

class BrowserVideo : public swh::testing::TempFolderTest {};

// A flat picture of one brightness: which frame the copy shows is read from its mean.
std::vector<std::uint8_t> flat(int brightness) {
  return std::vector<std::uint8_t>(static_cast<std::size_t>(kWidth) * kHeight,
                                   static_cast<std::uint8_t>(brightness));
}

TEST_F(BrowserVideo, EveryFrameAtItsTimeAndAGapFilledByTheFrameBefore) {
  CameraFileOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.fps = 25;
  o.threads = 1;
  const std::string source = path("cam1.mkv"), copy = path("cam1.webm");
  {
    CameraFileWriter out = CameraFileWriter::open(source, o);
    // Frames 0–9, then the camera drops 10–14, then 15–19; frame k is 10k + 20 bright.
    for (int k = 0; k < 20; ++k)
      if (k < 10 || k >= 15) out.write(flat(10 * k + 20), std::int64_t{k} * 40'000'000);
    out.finish();
  }
  write_browser_video(source, copy);
  const VideoInfo info = read_video_info(copy);
  ASSERT_TRUE(info.video);
  EXPECT_EQ(info.video->codec, "vp8");
  EXPECT_EQ(info.video->width, 640);
  EXPECT_EQ(info.video->height, 360);
  VideoFrameReader frames(copy);
  cv::Mat frame;
  double time_s = 0;
  int k = 0;
  for (; frames.next(frame, time_s); ++k) {
    const int shown = k >= 10 && k < 15 ? 9 : k;
    EXPECT_NEAR(cv::mean(frame)[1], 10 * shown + 20, 4) << "frame " << k;
    EXPECT_NEAR(time_s, k * 0.040, 1e-3) << "frame " << k;
  }
  EXPECT_EQ(k, 20) << "the gap's five frames are in the copy";
  EXPECT_FALSE(std::filesystem::exists(copy + ".partial"));
}

TEST_F(BrowserVideo, WhatHasNoPictureIsRefusedAndNothingIsLeft) {
  EXPECT_THROW(write_browser_video(path("none.mkv"), path("none.webm")), Error);
  const std::string noise = path("noise.mov");
  {
    std::FILE* f = std::fopen(noise.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("not a video at all", f);
    std::fclose(f);
  }
  try {
    write_browser_video(noise, path("noise.webm"));
    FAIL() << "a file that is no video made a copy";
  } catch (const Error& e) {
    EXPECT_NE(e.where().source.find("noise.mov"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path("noise.webm")));
  EXPECT_FALSE(std::filesystem::exists(path("noise.webm.partial")));
}

}  // namespace
}  // namespace swh::formats
