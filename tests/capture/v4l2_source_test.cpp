// V4L2 devices: the mode chosen from what a device offers, the driver's stamps moved to real
// time, and, where this machine has a /dev/video device, frames streamed from it.
#include "capture/v4l2_source.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/cameras.hpp"
#include "swh/error.hpp"

namespace swh::capture {
namespace {

// What a common USB webcam offers.
std::vector<V4l2Mode> webcam() {
  return {{V4L2_PIX_FMT_MJPEG, 1920, 1080, {30, 60}},
          {V4L2_PIX_FMT_MJPEG, 1280, 720, {30}},
          {V4L2_PIX_FMT_YUYV, 640, 480, {30}},
          {V4L2_PIX_FMT_YUYV, 1920, 1080, {5}}};
}

TEST(V4l2, FourccNamesAndLayouts) {
  EXPECT_EQ(fourcc_name(V4L2_PIX_FMT_MJPEG), "MJPG");
  EXPECT_EQ(fourcc_of("YUYV"), V4L2_PIX_FMT_YUYV);
  EXPECT_FALSE(fourcc_of("YUV"));
  EXPECT_FALSE(fourcc_of("YU\nV"));
  EXPECT_EQ(layout_of_fourcc(V4L2_PIX_FMT_GREY), PixelLayout::mono8);
  EXPECT_EQ(layout_of_fourcc(V4L2_PIX_FMT_SRGGB8), PixelLayout::bayer_rggb8);
  EXPECT_FALSE(layout_of_fourcc(V4L2_PIX_FMT_H264));
}

TEST(V4l2, TheModeIsTheOneAskedForElseTheLargestMjpegAtItsHighestRate) {
  V4l2Choice c = choose_v4l2_mode(webcam(), {}, "/dev/video0");
  EXPECT_EQ(fourcc_name(c.mode.fourcc), "MJPG");
  EXPECT_EQ(c.mode.width, 1920);
  EXPECT_EQ(c.fps, 60);
  c = choose_v4l2_mode(webcam(), swh::testing::camera_settings("YUYV", 0, 0, 0), "/dev/video0");
  EXPECT_EQ(c.mode.width, 1920);
  EXPECT_EQ(c.fps, 5);
  c = choose_v4l2_mode(webcam(), swh::testing::camera_settings("YUYV", 0, 0, 30), "/dev/video0");
  EXPECT_EQ(c.mode.width, 640);
  c = choose_v4l2_mode(webcam(), swh::testing::camera_settings("", 1280, 720, 0), "/dev/video0");
  EXPECT_EQ(fourcc_name(c.mode.fourcc), "MJPG");
  EXPECT_EQ(c.mode.height, 720);
  try {
    choose_v4l2_mode(webcam(), swh::testing::camera_settings("GREY", 0, 0, 0), "/dev/video0");
    ADD_FAILURE() << "chose a format the device lacks";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::unsupported);
    EXPECT_NE(std::string(e.what()).find("MJPG 1920x1080, MJPG 1280x720, YUYV 640x480"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      choose_v4l2_mode(webcam(), swh::testing::camera_settings("H264", 0, 0, 0), "/dev/video0"),
      Error);
  EXPECT_THROW(choose_v4l2_mode({}, {}, "/dev/video0"), Error);
}

TEST(V4l2, DriverStampsBecomeRealTime) {
  const std::int64_t offset = measure_real_minus_monotonic_ns();
  timespec real{}, mono{};
  clock_gettime(CLOCK_REALTIME, &real);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  const std::int64_t expected =
      (std::int64_t{real.tv_sec} - mono.tv_sec) * 1'000'000'000 + (real.tv_nsec - mono.tv_nsec);
  EXPECT_NEAR(static_cast<double>(offset), static_cast<double>(expected), 1e6);

  v4l2_buffer b{};
  b.timestamp = {100, 250000};
  b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
  EXPECT_EQ(v4l2_stamp(b, 1'000'000'000'000, 25).host_ns, 1'000'000'000'000 + 100'250'000'000);
  b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_EOF;
  EXPECT_EQ(v4l2_stamp(b, 0, 25).host_ns, 100'250'000'000 - 40'000'000) << "end of frame";
  b.flags = V4L2_BUF_FLAG_TIMESTAMP_COPY | V4L2_BUF_FLAG_TSTAMP_SRC_SOE | V4L2_BUF_FLAG_TIMECODE;
  b.timecode.hours = 10;
  b.timecode.minutes = 2;
  b.timecode.seconds = 3;
  b.timecode.frames = 4;
  const V4l2Stamp s = v4l2_stamp(b, 5, 25);
  EXPECT_EQ(s.host_ns, 100'250'000'000);
  EXPECT_EQ(s.timecode, "10:02:03:04");
}

TEST(V4l2, ADeviceThatIsNotThereIsNotFound) {
  try {
    open_v4l2_device("/dev/video-none", {});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
  }
}

TEST(V4l2, FramesFromThisMachinesDevice) {
  if (!std::filesystem::exists("/dev/video0"))
    GTEST_SKIP() << "this machine has no /dev/video0: the V4L2 device is tested where one is";
  std::unique_ptr<FrameSource> device = open_v4l2_device("/dev/video0", {});
  device->start();
  std::size_t frames = 0;
  std::int64_t last = 0;
  for (int tries = 0; frames < 10 && tries < 30; ++tries) {
    if (const auto f = device->next(std::chrono::milliseconds(1000))) {
      EXPECT_GT(f->host_ns, last);
      last = f->host_ns;
      EXPECT_FALSE(f->data.empty());
      ++frames;
    }
  }
  device->stop();
  EXPECT_EQ(frames, 10u);
}

}  // namespace
}  // namespace swh::capture
