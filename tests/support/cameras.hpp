// Cameras as the capture tests and benchmarks name and set them (capture/frame_source.hpp,
// capture/aravis_source.hpp): by Aravis id, by address, and what they are asked to deliver.
#pragma once

#include <string>

#include "capture/aravis_source.hpp"

namespace swh::testing {

inline capture::CameraAddress camera_by_id(const std::string& id) {
  capture::CameraAddress a;
  a.device_id = id;
  return a;
}

inline capture::CameraAddress camera_at(const std::string& address) {
  capture::CameraAddress a;
  a.address = address;
  return a;
}

// Zero or empty: as the camera is set.
inline capture::CameraSettings camera_settings(const std::string& pixel_format, int width,
                                               int height, double fps) {
  capture::CameraSettings s;
  s.pixel_format = pixel_format;
  s.width = width;
  s.height = height;
  s.fps = fps;
  return s;
}

}  // namespace swh::testing
