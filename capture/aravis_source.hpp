// GigE Vision and USB3 Vision cameras through Aravis 0.8. A camera is opened by its address
// (a GigE camera at a known IP: no discovery, nothing sent beyond that camera) or by its Aravis
// device id (which asks every interface: GigE discovery broadcasts). Its stream is given about a
// second of buffers, packet resend, a socket buffer sized for a frame and the largest packet the
// path carries; what the camera refuses is an error that names what it offers.
//
//   CameraAddress at{.address = "192.168.10.21"};
//   std::unique_ptr<FrameSource> cam = open_aravis_camera(at, {.pixel_format = "Mono8", .fps =
//   30});
#pragma once

#include <memory>
#include <string>

#include "capture/frame_source.hpp"

namespace swh::capture {

struct CameraAddress {
  std::string address;    // a GigE Vision camera's IPv4 address ("127.0.0.1" for the fake)
  std::string device_id;  // or an Aravis device id ("Fake_1", "Basler-21234567")
};

// Throws swh::Error: not_found when no camera answers there, unsupported for a setting the
// camera refuses (naming what it offers), io_error for a camera that cannot be controlled (in
// use by another host).
std::unique_ptr<FrameSource> open_aravis_camera(const CameraAddress& where,
                                                const CameraSettings& settings);

// Makes Aravis's in-process fake camera ("Fake_1") the only one open_aravis_camera can find by
// id, and stops it asking the network: for tests.
void use_only_aravis_fake_interface();

}  // namespace swh::capture
