// A camera recorded into a take's folder: Aravis's fake cameras (in-process, and the GigE
// Vision one over UDP, killed and restarted mid-take), the files read back by swh's readers,
// and a disk that fills. Inside the private network namespace of private_network_main.cpp.
#include "capture/camera_recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "capture/aravis_source.hpp"
#include "capture/frame_sidecar.hpp"
#include "formats/video.hpp"
#include "support/cameras.hpp"
#include "support/private_network.hpp"
#include "support/run_program.hpp"
#include "support/small_disk.hpp"
#include "support/temp_folder.hpp"

namespace swh::capture {
namespace {

using namespace std::chrono_literals;

std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int frames_in(const std::string& video) {
  formats::VideoFrameReader reader(video);
  cv::Mat frame;
  double t = 0;
  int n = 0;
  while (reader.next(frame, t)) ++n;
  return n;
}

class Recorder : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!swh::testing::only_loopback())
      GTEST_SKIP() << "not in a private network namespace (unshare --net is refused here): "
                      "skipped, as Aravis must send nothing beyond loopback";
    use_only_aravis_fake_interface();
  }
  RecorderOptions options(const std::string& folder) {
    RecorderOptions o;
    o.name = "cam1";
    o.folder = folder;
    o.session_rate = rates::fps25;
    o.gone_after = 1000ms;
    o.reopen_every = 300ms;
    return o;
  }
};

TEST_F(Recorder, EveryFrameIsInTheFileAndTheSidecarOnTheSessionClock) {
  CameraRecorder recorder(
      [] {
        return open_aravis_camera(swh::testing::camera_by_id("Fake_1"),
                                  swh::testing::camera_settings("Mono8", 320, 240, 25));
      },
      options(path("")));
  recorder.start();
  std::this_thread::sleep_for(2500ms);
  const RecorderStatus live = recorder.status();
  EXPECT_TRUE(live.recording);
  EXPECT_NEAR(live.measured_fps, 25, 3);
  EXPECT_GT(live.write_bytes_per_s, 0);
  recorder.stop();
  const RecorderStatus done = recorder.status();
  EXPECT_FALSE(done.recording);
  EXPECT_TRUE(done.error.empty()) << done.error;
  EXPECT_FALSE(done.lost_frames());
  ASSERT_EQ(done.files.size(), 1u);
  EXPECT_GE(done.frames, 55u);

  const SidecarRead sidecar = parse_sidecar(slurp(path("cam1.frames.csv")), "cam1.frames.csv");
  EXPECT_FALSE(sidecar.cut_short);
  EXPECT_EQ(sidecar.sidecar.frames.size(), done.frames);
  EXPECT_EQ(sidecar.sidecar.clock, ClockSource::camera);
  EXPECT_EQ(sidecar.sidecar.frames_lost(), 0u);
  EXPECT_EQ(frames_in(path("cam1.mkv")), static_cast<int>(done.frames));
  const formats::VideoInfo info = formats::read_video_info(path("cam1.mkv"));
  EXPECT_EQ(info.timecode_text, sidecar.sidecar.frames.front().timecode);
  ASSERT_TRUE(info.video.has_value());
  EXPECT_EQ(info.video->codec, "ffv1");
  EXPECT_EQ(info.video->width, 320);
  // Frames 40 ms apart on the session clock, as the camera took them.
  const auto& f = sidecar.sidecar.frames;
  for (std::size_t i = 1; i < f.size(); ++i)
    EXPECT_NEAR(f[i].time_of_day_s - f[i - 1].time_of_day_s, 0.04, 0.01) << i;
}

TEST_F(Recorder, ACameraThatGoesAwayEndsItsFileAndIsRecordedAgainWhenItReturns) {
  const char* fake = "/usr/bin/arv-fake-gv-camera-0.8";
  if (!std::filesystem::exists(fake)) GTEST_SKIP() << "aravis-tools is absent: skipped";
  auto camera = std::make_unique<swh::testing::Program>(
      std::vector<std::string>{fake, "-i", "127.0.0.1", "-s", "GV01"});
  std::this_thread::sleep_for(500ms);
  CameraRecorder recorder(
      [] { return open_aravis_camera(swh::testing::camera_at("127.0.0.1"), {}); },
      options(path("")));
  recorder.start();
  std::this_thread::sleep_for(2000ms);
  camera->signal(SIGKILL);  // its cable pulled
  camera->wait();
  camera.reset();
  std::this_thread::sleep_for(2000ms);
  camera = std::make_unique<swh::testing::Program>(
      std::vector<std::string>{fake, "-i", "127.0.0.1", "-s", "GV01"});
  std::this_thread::sleep_for(3000ms);
  recorder.stop();
  const RecorderStatus done = recorder.status();
  EXPECT_TRUE(done.camera_lost);
  EXPECT_TRUE(done.lost_frames());
  EXPECT_TRUE(done.error.empty()) << done.error;
  ASSERT_EQ(done.files.size(), 2u);
  EXPECT_EQ(done.files[1], path("cam1_part2.mkv"));
  for (const std::string& video : done.files) {
    EXPECT_GT(frames_in(video), 20) << video;
    const std::string frames = video.substr(0, video.size() - 4) + ".frames.csv";
    EXPECT_EQ(parse_sidecar(slurp(frames), frames).sidecar.frames.size(),
              static_cast<std::size_t>(frames_in(video)))
        << video;
  }
}

// A camera on a network that loses a tenth of its packets (arv-fake-gv-camera's -r 100 drops
// 100 in a thousand; the fake answers no resend): every frame comes incomplete, none shapes the
// camera clock, and still the frames file has its header and a line per frame. (The benchmark
// found a frames file without its header: it was written with the clock's first whole frame.)
TEST_F(Recorder, EveryFrameIncompleteStillMakesAFramesFile) {
  const char* fake = "/usr/bin/arv-fake-gv-camera-0.8";
  if (!std::filesystem::exists(fake)) GTEST_SKIP() << "aravis-tools is absent: skipped";
  swh::testing::Program camera({fake, "-i", "127.0.0.1", "-s", "GV01", "-r", "100"});
  std::this_thread::sleep_for(500ms);
  CameraRecorder recorder(
      [] { return open_aravis_camera(swh::testing::camera_at("127.0.0.1"), {}); },
      options(path("")));
  recorder.start();
  // Each frame waits out its missing packets' timeout: a loaded machine sees few a second.
  for (int i = 0; i < 100 && recorder.status().frames < 6; ++i) std::this_thread::sleep_for(100ms);
  recorder.stop();
  const RecorderStatus done = recorder.status();
  ASSERT_GE(done.frames, 3u) << done.error;
  EXPECT_EQ(done.frames_incomplete, done.frames);
  EXPECT_TRUE(done.lost_frames());
  // A frame that waited out its packets for longer than the camera's `gone_after` (a loaded
  // machine, a sanitizer build) ends the file, and the camera is recorded again into a part:
  // every part has its frames file, and together they hold every frame.
  ASSERT_GE(done.files.size(), 1u);
  EXPECT_EQ(done.files[0], path("cam1.mkv"));
  std::size_t in_files = 0;
  for (const std::string& video : done.files) {
    const std::string frames = video.substr(0, video.size() - 4) + ".frames.csv";
    const SidecarRead sidecar = parse_sidecar(slurp(frames), frames);
    for (const FrameRecord& f : sidecar.sidecar.frames) EXPECT_TRUE(f.incomplete);
    EXPECT_EQ(frames_in(video), static_cast<int>(sidecar.sidecar.frames.size())) << video;
    in_files += sidecar.sidecar.frames.size();
  }
  EXPECT_EQ(in_files, done.frames);
}

TEST_F(Recorder, AFullDiskStopsTheRecordingAndSaysSo) {
  swh::testing::SmallDisk disk(path("disk"), "3m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: skipped";
  CameraSettings big = swh::testing::camera_settings("Mono8", 640, 480, 25);
  big.width = 640;
  big.height = 480;
  CameraRecorder recorder(
      [big] { return open_aravis_camera(swh::testing::camera_by_id("Fake_1"), big); },
      options(path("disk")));
  recorder.start();
  for (int i = 0; i < 100 && recorder.status().recording; ++i) std::this_thread::sleep_for(100ms);
  const RecorderStatus s = recorder.status();
  EXPECT_FALSE(s.recording) << "a 3 MB disk holds a few seconds of this camera";
  EXPECT_NE(s.error.find("full"), std::string::npos) << s.error;
  recorder.stop();
  EXPECT_GT(s.frames, 0u);
}

}  // namespace
}  // namespace swh::capture
