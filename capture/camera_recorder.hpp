// One camera recorded into a take's folder, on a thread of its own: each frame written as it
// comes (capture/frame_source.hpp into formats/camera_file_writer.hpp), its line added to the
// sidecar (capture/frame_sidecar.hpp) with its time on the session clock, both files flushed to
// disk every second, so that a kill or a power cut loses at most the last second. A camera that
// stops sending ends its file cleanly and is opened again until it returns, into a file of its
// own (NAME_part2.mkv), as does a recorder started again on a take that has files; a disk that
// fills stops the recording and says so.
//
//   CameraRecorder cam(open_camera, {.name = "cam1", .folder = take_folder, .session_rate = r});
//   cam.start();
//   ...                          // cam.status(): frames, lost, fps, MB/s
//   cam.stop();                  // closes the files; cam.status().files lists them
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "capture/frame_source.hpp"
#include "core/frame_rate.hpp"

namespace swh::capture {

struct RecorderOptions {
  std::string name;    // the camera's name in the session: the files' stem
  std::string folder;  // the take's folder
  FrameRate session_rate = rates::fps25;
  // No frame for this long: the camera is gone (its file is closed, it is opened again).
  std::chrono::milliseconds gone_after{2000};
  // A camera just opened may take longer for its first frame (GigE Vision cameras wait out the
  // last controller's heartbeat, 3 s by default).
  std::chrono::milliseconds first_frame_within{6000};
  std::chrono::milliseconds reopen_every{1000};
};

struct RecorderStatus {
  std::string camera;  // its description
  bool recording = false;
  bool camera_lost = false;  // it went away during the take (it may have come back)
  std::string error;         // what stopped the recording (a full disk), empty while fine
  bool disk_failed = false;  // the error is the disk's (every camera of a take writes there)
  std::uint64_t frames = 0, frames_lost = 0, frames_incomplete = 0;
  double measured_fps = 0;       // over the last second
  double write_bytes_per_s = 0;  // over the last second
  std::uint64_t bytes_written = 0;
  SourceStatistics camera_statistics;
  std::vector<std::string> files;  // the videos written, each with its .frames.csv
  bool lost_frames() const { return frames_lost > 0 || frames_incomplete > 0 || camera_lost; }
};

class CameraRecorder {
 public:
  // `open` gives the camera, opened and set (again after it went away); it throws swh::Error
  // when it cannot.
  using Opener = std::function<std::unique_ptr<FrameSource>()>;
  CameraRecorder(Opener open, RecorderOptions options);
  ~CameraRecorder();
  CameraRecorder(const CameraRecorder&) = delete;
  CameraRecorder& operator=(const CameraRecorder&) = delete;

  void start();
  // Ends the recording: the files are finished and flushed.
  void stop();
  RecorderStatus status() const;

 private:
  void run();
  void record_from(FrameSource& source, int& part);

  Opener open_;
  RecorderOptions options_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex mutex_;
  RecorderStatus status_;
};

}  // namespace swh::capture
