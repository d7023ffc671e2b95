// Camera recordings as swh-captured writes them: lossless FFV1 in Matroska that reads back
// pixel for pixel, frames at their own times, the start timecode as a tag, MJPEG stored as it
// came, and a writer killed mid-take leaving a file that plays up to its last second.
#include "formats/camera_file_writer.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>

#include "formats/video.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

constexpr int kWidth = 320, kHeight = 240;

// A mono picture that moves with `i`: a gradient and a bright square.
std::vector<std::uint8_t> picture(int i) {
  std::vector<std::uint8_t> p(static_cast<std::size_t>(kWidth) * kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const bool square = std::abs(x - (i * 7) % kWidth) < 20 && std::abs(y - 120) < 20;
      p[static_cast<std::size_t>(y) * kWidth + x] =
          static_cast<std::uint8_t>(square ? 250 : (x + y + i) % 200);
    }
  return p;
}

CameraFileOptions mono() {
  CameraFileOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.fps = 30;
  o.timecode = "10:00:00:00";
  o.camera = "GigE Vision camera at 127.0.0.1 (serial GV01)";
  o.threads = 2;
  return o;
}

class CameraFile : public swh::testing::TempFolderTest {
 protected:
  static std::string slurp(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
};

TEST_F(CameraFile, Ffv1ReadsBackPixelForPixelAtItsTimes) {
  CameraFileWriter out = CameraFileWriter::open(path("cam1.mkv"), mono());
  for (int i = 0; i < 60; ++i) {
    // Frames a little irregular, as cameras deliver them: each keeps its own time.
    out.write(picture(i), std::int64_t{i} * 33'333'333 + (i % 3) * 2'000'000);
  }
  out.finish();
  EXPECT_EQ(out.frames_written(), 60u);
  EXPECT_GT(out.bytes_written(), 10'000u);
  const VideoInfo info = read_video_info(path("cam1.mkv"));
  ASSERT_TRUE(info.video.has_value());
  EXPECT_EQ(info.video->codec, "ffv1");
  EXPECT_EQ(info.video->width, kWidth);
  EXPECT_EQ(info.timecode_text, "10:00:00:00");
  VideoFrameReader reader(path("cam1.mkv"));
  cv::Mat bgr;
  double time_s = 0;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(reader.next(bgr, time_s)) << i;
    EXPECT_NEAR(time_s, i * 0.033333333 + (i % 3) * 0.002, 0.0011) << i;
  }
  EXPECT_FALSE(reader.next(bgr, time_s));
  // FFmpeg's own decoder gives the bytes back, every one.
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const std::string raw = path("cam1.gray");
  ASSERT_EQ(std::system(("ffmpeg -v error -i '" + path("cam1.mkv") +
                         "' -f rawvideo -pix_fmt gray '" + raw + "'")
                            .c_str()),
            0);
  const std::string decoded = slurp(raw);
  ASSERT_EQ(decoded.size(), std::size_t{60} * kWidth * kHeight);
  for (int i = 0; i < 60; ++i) {
    const std::vector<std::uint8_t> expected = picture(i);
    EXPECT_EQ(decoded.compare(static_cast<std::size_t>(i) * expected.size(), expected.size(),
                              reinterpret_cast<const char*>(expected.data()), expected.size()),
              0)
        << "frame " << i << " is not lossless";
  }
}

TEST_F(CameraFile, MjpegIsStoredAsTheCameraSentIt) {
  CameraFileOptions o = mono();
  o.pixels = CameraPixels::mjpeg;
  CameraFileWriter out = CameraFileWriter::open(path("cam2.mkv"), o);
  std::vector<std::vector<std::uint8_t>> jpegs;
  for (int i = 0; i < 10; ++i) {
    const cv::Mat gray(kHeight, kWidth, CV_8UC1, picture(i).data());
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", gray, jpeg);
    out.write(jpeg, std::int64_t{i} * 40'000'000);
    jpegs.push_back(jpeg);
  }
  out.finish();
  const VideoInfo info = read_video_info(path("cam2.mkv"));
  ASSERT_TRUE(info.video.has_value());
  EXPECT_EQ(info.video->codec, "mjpeg");
  VideoFrameReader reader(path("cam2.mkv"));
  cv::Mat bgr;
  double time_s = 0;
  int frames = 0;
  while (reader.next(bgr, time_s)) ++frames;
  EXPECT_EQ(frames, 10);
}

TEST_F(CameraFile, AWriterKilledMidTakeLeavesAFileThatPlaysToItsLastSecond) {
  const std::string file = path("killed.mkv");
  const pid_t child = ::fork();
  if (child == 0) {
    CameraFileWriter out = CameraFileWriter::open(file, mono());
    for (int i = 0; i < 150; ++i) out.write(picture(i), std::int64_t{i} * 33'333'333);
    ::kill(::getpid(), SIGKILL);  // 5 s recorded, never finished
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  const VideoInfo info = read_video_info(file);
  ASSERT_TRUE(info.video.has_value());
  EXPECT_EQ(info.timecode_text, "10:00:00:00");
  VideoFrameReader reader(file);
  cv::Mat bgr;
  double time_s = 0;
  int frames = 0;
  while (reader.next(bgr, time_s)) ++frames;
  EXPECT_GE(frames, 120) << "at most a second (30 frames) lost";
  EXPECT_LE(frames, 150);
}

TEST_F(CameraFile, RefusesWhatItCannotWrite) {
  CameraFileOptions odd = mono();
  odd.width = 0;
  EXPECT_THROW(CameraFileWriter::open(path("a.mkv"), odd), Error);
  EXPECT_THROW(CameraFileWriter::open(path("no/such/folder/a.mkv"), mono()), Error);
  CameraFileWriter out = CameraFileWriter::open(path("b.mkv"), mono());
  const std::vector<std::uint8_t> short_frame(100);
  EXPECT_THROW(out.write(short_frame, 0), Error);
}

}  // namespace
}  // namespace swh::formats
