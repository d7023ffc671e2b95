// A camera's frames as swh-captured records them: Matroska, with FFV1 (lossless, sliced over
// the cores) for mono, Bayer and YUYV sensors and MJPEG passed through as the camera sent it;
// the first frame's timecode and the camera's name as tags; each frame at its own time (ms).
// Clusters close every second and every packet is flushed to the file, so that a recorder
// killed mid-take leaves a file that plays up to its last second (Matroska needs no index).
//
//   CameraFileWriter out = CameraFileWriter::open("cam1.mkv", {.width = 2048, .height = 2048,
//                                                 .pixels = CameraPixels::gray8, ...});
//   out.write(frame_bytes, time_ns);   // time since the file's first frame
//   out.finish();
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace swh::formats {

enum class CameraPixels {
  gray8,    // mono or a Bayer mosaic, one byte a pixel: FFV1
  yuyv422,  // packed 4:2:2: FFV1 as planar 4:2:2
  mjpeg,    // each frame a JPEG: stored as it came
};

struct CameraFileOptions {
  int width = 0, height = 0;
  CameraPixels pixels = CameraPixels::gray8;
  double fps = 25;            // the camera's nominal rate (for players; frames keep their times)
  std::string bayer_pattern;  // "RGGB", "GRBG", "GBRG", "BGGR": a tag; empty for mono
  std::string timecode;       // the first frame's label on the session clock, a tag
  std::string camera;         // the camera's description, the file's title
  int threads = 0;            // FFV1's; 0: one per core
};

class CameraFileWriter {
 public:
  // Throws swh::Error: io_error (the file cannot be made; a full disk says so), unsupported.
  static CameraFileWriter open(const std::string& path, const CameraFileOptions& options);
  CameraFileWriter(CameraFileWriter&&) noexcept;
  CameraFileWriter& operator=(CameraFileWriter&&) noexcept;
  // An unfinished file is kept as far as it was written: it is a recording.
  ~CameraFileWriter();

  // One frame's bytes (width × height for gray8, twice that for yuyv422, a JPEG for mjpeg) at
  // `time_ns` after the first frame; times must increase. Throws swh::Error (io_error) when the
  // file cannot take it (a full disk), invalid_argument for a frame of the wrong size.
  void write(std::span<const std::uint8_t> frame, std::int64_t time_ns);
  // What was written so far, to the disk itself (fdatasync): a power cut keeps it.
  void sync_to_disk();
  // Flushes the encoder and writes the index and duration, to the disk; once.
  void finish();
  std::uint64_t bytes_written() const;
  std::uint64_t frames_written() const;

 private:
  struct State;
  explicit CameraFileWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace swh::formats
