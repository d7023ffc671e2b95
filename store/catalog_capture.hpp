// The catalog's live capture (tables cameras, capture_takes): the cameras added to a session
// with their settings, and the takes the operator started and stopped, with what each camera
// recorded. swh-captured does what they ask; the `swh capture` commands ask it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/catalog_part.hpp"

namespace swh::store {

enum class CameraKind { aravis, v4l2 };
inline constexpr EnumNames<CameraKind, 2> kCameraKindNames{"camera kind", {"aravis", "v4l2"}};

struct CameraRecord {
  std::int64_t id = 0;
  std::int64_t session_id = 0;
  std::string name;  // the files' stem in each take: "cam1"
  CameraKind kind = CameraKind::aravis;
  std::string address;    // aravis: a GigE camera's IPv4 address, or
  std::string device_id;  // aravis: the Aravis device id
  std::string device;     // v4l2: /dev/videoN
  std::string settings;   // JSON: pixel_format, width, height, fps, exposure_us
  std::string added_at;
};

struct CaptureTakeRecord {
  std::int64_t id = 0;
  std::int64_t session_id = 0;
  int line = 0, take = 0;
  std::string folder;  // the take's folder in the drop folder
  std::string requested_at, started_at, stop_requested_at, stopped_at;
  std::string report;  // JSON: per camera, what it recorded and lost; set when stopped
  bool open() const { return stopped_at.empty(); }
};

class CaptureTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  // Throws swh::Error (conflict) for a name the session's cameras already have.
  std::int64_t add_camera(const CameraRecord& camera);
  std::vector<CameraRecord> cameras(std::int64_t session_id);
  // Throws swh::Error (not_found) for a camera the session lacks.
  void remove_camera(std::int64_t session_id, const std::string& name);

  std::int64_t request_take(const CaptureTakeRecord& take);
  // The take being recorded or asked for, if any.
  std::optional<CaptureTakeRecord> open_take(std::int64_t session_id);
  std::vector<CaptureTakeRecord> takes(std::int64_t session_id);
  void mark_started(std::int64_t take_id);
  void request_stop(std::int64_t take_id);
  void mark_stopped(std::int64_t take_id, const std::string& report);
};

}  // namespace swh::store
