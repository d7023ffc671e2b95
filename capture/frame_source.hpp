// A camera as the recorder sees it: frames, each with the camera's id and times, and the
// camera's own count of what went wrong. Two kinds: machine-vision cameras through Aravis
// (GigE Vision, USB3 Vision: aravis_source.hpp) and V4L2 devices (webcams, capture cards:
// v4l2_source.hpp).
//
//   std::unique_ptr<FrameSource> camera = open_aravis_camera({.address = "127.0.0.1"}, settings);
//   camera->start();
//   while (auto frame = camera->next(std::chrono::milliseconds(500))) write(*frame);
//   camera->stop();
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "capture/camera_clock.hpp"
#include "swh/enum_names.hpp"

namespace swh::capture {

// How a frame's bytes are laid out. Bayer mosaics are kept as they are (one byte a pixel, the
// pattern in the file's tags): demosaicing belongs to whoever looks at them.
enum class PixelLayout { mono8, bayer_rggb8, bayer_grbg8, bayer_gbrg8, bayer_bggr8, yuyv, mjpeg };
inline constexpr EnumNames<PixelLayout, 7> kPixelLayoutNames{
    "pixel layout",
    {"mono8", "bayer_rggb8", "bayer_grbg8", "bayer_gbrg8", "bayer_bggr8", "yuyv", "mjpeg"}};

// What a camera is asked to deliver; zero or empty: as the camera is set.
struct CameraSettings {
  std::string pixel_format;  // the camera's name for it: "Mono8", "BayerRG8", "MJPG", "YUYV"
  int width = 0, height = 0;
  double fps = 0;
  std::optional<double> exposure_us;
};

struct CapturedFrame {
  std::uint64_t frame_id = 0;
  std::optional<std::int64_t> device_ns;  // the camera's clock, when it has one
  std::int64_t host_ns = 0;               // host real time: the driver's stamp, or arrival
  bool complete = true;                   // false: packets missing (their bytes are zero)
  int width = 0, height = 0;
  PixelLayout layout = PixelLayout::mono8;
  std::span<const std::uint8_t> data;  // valid until the next call of next() or stop()
};

struct SourceStatistics {
  std::uint64_t completed = 0;  // frames delivered whole
  std::uint64_t failures = 0;   // frames that came incomplete or not at all
  std::uint64_t underruns = 0;  // frames dropped for want of a free buffer
  std::uint64_t resent_packets = 0, missing_packets = 0;  // GigE Vision only
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // What the camera runs at once opened and set: the recorder's file and sidecar say so.
  virtual std::string description() const = 0;  // "Aravis Fake GV01 at 127.0.0.1"
  virtual ClockSource clock() const = 0;
  virtual double fps() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual PixelLayout layout() const = 0;

  virtual void start() = 0;
  // The next frame, or nullopt when none came within `timeout` (a camera that went away stops
  // sending). Throws swh::Error (io_error) when the device is gone for good.
  virtual std::optional<CapturedFrame> next(std::chrono::milliseconds timeout) = 0;
  virtual void stop() = 0;
  virtual SourceStatistics statistics() const = 0;
};

}  // namespace swh::capture
