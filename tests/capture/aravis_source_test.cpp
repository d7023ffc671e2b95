// Cameras through Aravis: its in-process fake camera, and its GigE Vision fake camera
// (arv-fake-gv-camera-0.8), a real GVCP/GVSP camera over UDP, opened by address. These tests
// run only inside a private network namespace (tests/support/private_network_main.cpp makes one):
// Aravis may send nothing beyond loopback.
#include "capture/aravis_source.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "support/cameras.hpp"
#include "support/private_network.hpp"
#include "support/run_program.hpp"
#include "swh/error.hpp"

namespace swh::capture {
namespace {

using namespace std::chrono_literals;

class Aravis : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!swh::testing::only_loopback())
      GTEST_SKIP() << "not in a private network namespace (unshare --net is refused here): "
                      "skipped, as Aravis must send nothing beyond loopback";
    use_only_aravis_fake_interface();
  }
};

struct Grabbed {
  std::size_t frames = 0, complete = 0;
  std::uint64_t first_id = 0, last_id = 0;
  bool timestamps_rise = true;
};

Grabbed grab(FrameSource& camera, std::size_t count) {
  Grabbed g;
  std::optional<std::int64_t> last_device;
  camera.start();
  for (int misses = 0; g.frames < count && misses < 10;) {
    const std::optional<CapturedFrame> f = camera.next(1000ms);
    if (!f) {
      ++misses;
      continue;
    }
    if (g.frames == 0) g.first_id = f->frame_id;
    g.last_id = f->frame_id;
    ++g.frames;
    if (f->complete) ++g.complete;
    EXPECT_EQ(f->data.size(), static_cast<std::size_t>(f->width) * f->height);
    if (f->device_ns && last_device) g.timestamps_rise &= *f->device_ns > *last_device;
    last_device = f->device_ns;
  }
  camera.stop();
  return g;
}

TEST_F(Aravis, TheInProcessFakeCameraIsSetAndStreams) {
  std::unique_ptr<FrameSource> camera = open_aravis_camera(
      swh::testing::camera_by_id("Fake_1"), swh::testing::camera_settings("Mono8", 640, 480, 25));
  EXPECT_EQ(camera->width(), 640);
  EXPECT_EQ(camera->height(), 480);
  EXPECT_DOUBLE_EQ(camera->fps(), 25);
  EXPECT_EQ(camera->layout(), PixelLayout::mono8);
  const Grabbed g = grab(*camera, 10);
  EXPECT_EQ(g.frames, 10u);
  EXPECT_EQ(g.complete, 10u);
  EXPECT_GT(g.last_id, g.first_id);
  EXPECT_TRUE(g.timestamps_rise);
  EXPECT_GE(camera->statistics().completed, 10u);
}

TEST_F(Aravis, ASettingTheCameraRefusesNamesWhatItOffers) {
  auto refusal = [](const CameraSettings& settings) -> std::string {
    try {
      open_aravis_camera(swh::testing::camera_by_id("Fake_1"), settings);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Errc::unsupported) << e.what();
      return e.what();
    }
    return "accepted";
  };
  const std::string format = refusal(swh::testing::camera_settings("RGB8Planar", 0, 0, 0));
  EXPECT_NE(format.find("it offers"), std::string::npos) << format;
  EXPECT_NE(format.find("Mono8"), std::string::npos) << format;
  EXPECT_NE(refusal(swh::testing::camera_settings("", 0, 0, 100000)).find("fps"),
            std::string::npos);
  EXPECT_NE(refusal(swh::testing::camera_settings("", 100000, 0, 0)).find("widths"),
            std::string::npos);
  try {
    open_aravis_camera(swh::testing::camera_by_id("NoSuchCamera"), {});
    ADD_FAILURE() << "opened a camera that is not there";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
  }
}

constexpr const char* kFakeGigECamera = "/usr/bin/arv-fake-gv-camera-0.8";

// The GigE Vision fake camera on 127.0.0.1: `lost_per_thousand` of its packets are dropped
// (`-r`), which packet resend must win back.
class FakeGigECamera {
 public:
  explicit FakeGigECamera(const std::string& address, const std::string& serial, int lost = 0)
      : program_({kFakeGigECamera, "-i", address, "-s", serial, "-r", std::to_string(lost)}) {
    std::this_thread::sleep_for(500ms);  // it binds its GVCP port
  }

 private:
  swh::testing::Program program_;
};

bool have_fake_gige_camera() {
  return std::filesystem::exists(kFakeGigECamera);
}

TEST_F(Aravis, AGigECameraOpenedByAddressDeliversEveryFrame) {
  if (!have_fake_gige_camera()) GTEST_SKIP() << "aravis-tools is absent: skipped";
  FakeGigECamera fake("127.0.0.1", "GV01");
  std::unique_ptr<FrameSource> camera =
      open_aravis_camera(swh::testing::camera_at("127.0.0.1"), {});
  EXPECT_NE(camera->description().find("127.0.0.1"), std::string::npos);
  EXPECT_NE(camera->description().find("GV01"), std::string::npos);
  const Grabbed g = grab(*camera, 60);
  EXPECT_EQ(g.frames, 60u);
  EXPECT_EQ(g.complete, 60u);
  EXPECT_EQ(g.last_id - g.first_id, 59u) << "no frame lost between";
  EXPECT_TRUE(g.timestamps_rise);
}

// The fake camera answers no resend request (Aravis 0.8's fake: "Unknown command"), so a frame
// that lost a packet stays incomplete; it is kept, flagged, with zeros where the packet was,
// and no frame is lost. (A real camera resends: the stream asks it to.)
TEST_F(Aravis, FramesThatLostPacketsAreKeptAndFlagged) {
  if (!have_fake_gige_camera()) GTEST_SKIP() << "aravis-tools is absent: skipped";
  FakeGigECamera fake("127.0.0.1", "GV02", 10);  // 1% of packets dropped
  std::unique_ptr<FrameSource> camera =
      open_aravis_camera(swh::testing::camera_at("127.0.0.1"), {});
  const Grabbed g = grab(*camera, 60);
  EXPECT_EQ(g.frames, 60u);
  EXPECT_LT(g.complete, 60u);
  // Ids count on past the 16-bit wrap of GigE Vision 1.x block ids (the fake's start at 65400).
  EXPECT_GE(g.last_id - g.first_id, 59u) << "every frame delivered, whole or not";
  EXPECT_LE(g.last_id - g.first_id, 61u) << "at most one came so late its place was gone";
  EXPECT_GT(camera->statistics().missing_packets, 0u);
}

TEST_F(Aravis, NoCameraAtAnAddressIsNotFound) {
  try {
    open_aravis_camera(swh::testing::camera_at("127.0.0.9"), {});
    ADD_FAILURE() << "opened a camera that is not there";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found) << e.what();
  }
}

}  // namespace
}  // namespace swh::capture
