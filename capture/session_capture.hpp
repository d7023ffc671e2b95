// What swh-captured does for one session: it watches the catalog for the takes the operator
// starts and stops (`swh capture start | stop`, store/catalog_capture.hpp), records every camera
// of the session into the take's folder in the drop folder while one runs (camera_recorder.hpp),
// stores what each camera recorded and lost with the take when it stops, and keeps a status file
// that `swh capture status` and `swh session status` show. A camera that fails does not stop the
// others; a full disk stops the take, said in its report.
//
//   SessionCapture capture(store, {.session = "day1"});
//   capture.run(stop_requested);   // until SIGTERM
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "capture/camera_recorder.hpp"
#include "store/catalog_capture.hpp"
#include "store/store.hpp"

namespace swh::capture {

struct SessionCaptureOptions {
  std::string session;
  std::chrono::milliseconds poll{100};          // how often the catalog is read for start and stop
  std::function<void(const std::string&)> log;  // what happens, a line at a time
  std::function<void(const std::string&)> on_status;  // a one-line summary, for systemd
};

// The camera a catalog record describes, opened and set; throws as the sources do.
std::unique_ptr<FrameSource> open_camera(const store::CameraRecord& camera);
// A camera's settings as the catalog keeps them (JSON) and back.
std::string settings_json(const CameraSettings& settings);
CameraSettings settings_of(const std::string& json, const std::string& camera);

// The status file: STORE/logs/captured-SESSION.status.json, replaced whole. Reading a status
// that is not there gives null.
std::string capture_status_path(const store::Store& store, const std::string& session);
nlohmann::json read_capture_status(const store::Store& store, const std::string& session);

class SessionCapture {
 public:
  // Throws swh::Error (not_found) for a session the store lacks or one without a drop folder.
  SessionCapture(store::Store& store, SessionCaptureOptions options);
  ~SessionCapture();

  // Until `stop` is true; then a take being recorded is stopped and stored as one.
  void run(const std::atomic<bool>& stop);

 private:
  struct Recording;
  void start_take(const store::CaptureTakeRecord& take);
  void stop_take(const std::string& why);
  void write_status();

  store::Store& store_;
  SessionCaptureOptions options_;
  std::int64_t session_id_ = 0;
  std::string drop_folder_;
  FrameRate rate_ = rates::fps25;
  std::unique_ptr<Recording> recording_;
};

}  // namespace swh::capture
