// Webcams, HDMI/SDI capture cards and other V4L2 devices (/dev/videoN): the format negotiated
// from what the device offers (MJPEG passed through as the device compresses it, YUYV and GREY
// kept raw), memory-mapped streaming buffers, and each frame's time from the driver's stamp:
// CLOCK_MONOTONIC moved to real time by a measured offset, start of exposure or end of frame as
// the flags say, and the SMPTE timecode when a driver fills it.
//
//   std::unique_ptr<FrameSource> card = open_v4l2_device("/dev/video0", {.pixel_format = "MJPG"});
#pragma once

#include <linux/videodev2.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capture/frame_source.hpp"

namespace swh::capture {

// One size of one format a device offers, with the frame rates it offers at that size.
struct V4l2Mode {
  std::uint32_t fourcc = 0;  // V4L2_PIX_FMT_MJPEG, _YUYV, _GREY, ...
  int width = 0, height = 0;
  std::vector<double> fps;  // discrete rates; empty when the device did not say
};

struct V4l2Choice {
  V4l2Mode mode;
  double fps = 0;  // the rate asked for (0: the device's own)
};

// The fourcc as its four letters ("MJPG"); and back, nullopt for a name that is not four
// printable letters.
std::string fourcc_name(std::uint32_t fourcc);
std::optional<std::uint32_t> fourcc_of(const std::string& name);
// The layout swh records a fourcc as; nullopt for one it does not record.
std::optional<PixelLayout> layout_of_fourcc(std::uint32_t fourcc);

// The mode to ask for: the settings' format (by fourcc name) or else MJPEG, YUYV, GREY in that
// order of preference; their size or else the largest; their rate or else the highest offered.
// Throws swh::Error (unsupported) naming what the device offers when nothing matches.
V4l2Choice choose_v4l2_mode(const std::vector<V4l2Mode>& offered, const CameraSettings& settings,
                            const std::string& device);

// CLOCK_REALTIME minus CLOCK_MONOTONIC, in nanoseconds, read between two monotonic readings a
// few times and taken where they lie closest: what a driver's monotonic stamp is moved by.
std::int64_t measure_real_minus_monotonic_ns();

struct V4l2Stamp {
  std::int64_t host_ns = 0;  // real time of the frame's start of exposure (as near as known)
  std::optional<std::string> timecode;  // the driver's SMPTE timecode, "HH:MM:SS:FF"
};
// A dequeued buffer's time: its timestamp (monotonic, or already real time on old drivers)
// moved by `real_minus_monotonic_ns`; an end-of-frame stamp moved back by one frame period.
V4l2Stamp v4l2_stamp(const v4l2_buffer& buffer, std::int64_t real_minus_monotonic_ns, double fps);

// Throws swh::Error: not_found (no such device), unsupported (not a streaming capture device, or
// no mode matches: naming what it offers), io_error.
std::unique_ptr<FrameSource> open_v4l2_device(const std::string& path,
                                              const CameraSettings& settings);

}  // namespace swh::capture
