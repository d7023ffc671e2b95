// A video file as a camcorder or a preview delivers it: BGR frames (OpenCV) encoded and muxed
// with libavcodec/libavformat, mono audio beside them, and for MOV a timecode track.
//
//   VideoWriter out = VideoWriter::open("take.mp4", {.container = "mp4", .video_codec = "libx264",
//                                                    .audio_codec = "aac", .width = 854, ...});
//   out.write_frame(bgr);          // one per 1/fps
//   out.write_audio(samples);      // any amount, at options.audio_rate
//   out.finish();
#pragma once

#include <memory>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace swh::formats {

struct VideoWriterOptions {
  std::string container = "mov";          // an FFmpeg muxer: "mov", "mp4", "webm"
  std::string video_codec = "mpeg4";      // an FFmpeg encoder: "mpeg4", "libx264", "libvpx"
  std::string audio_codec = "pcm_s16le";  // "pcm_s16le", "aac"; empty: no audio
  int width = 320, height = 240;          // even
  int fps_num = 25, fps_den = 1;
  int audio_rate = 48000;
  int bit_rate = 600000;  // video; libx264 uses its quality setting instead
  std::string timecode;   // MOV: the first frame's label, written as a tmcd track
};

class VideoWriter {
 public:
  // Throws swh::Error: unsupported (an encoder FFmpeg lacks, odd sizes), io_error.
  static VideoWriter open(const std::string& path, const VideoWriterOptions& options);
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  // Without finish(), the unfinished file is removed.
  ~VideoWriter();

  // A frame of options.width × options.height, 8-bit BGR.
  void write_frame(const cv::Mat& bgr);
  // Samples in [-1, 1]; encoded as the encoder's frames fill.
  void write_audio(std::span<const float> samples);
  // Encodes what is buffered (the last audio frame padded with silence) and closes the file;
  // once.
  void finish();

 private:
  struct State;
  explicit VideoWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace swh::formats
