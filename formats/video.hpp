// Camcorder video: stream facts and start timecode through libavformat (a QuickTime tmcd track,
// a container tag, or DV's own packs), the timecode of every DV frame from its subcode packs,
// the video's own audio track (for sync against the audio recorder), and frames through OpenCV
// with their timestamps.
//
//   VideoInfo clip = read_video_info("cam1.mov");   // clip.start_timecode(): 10:00:00:00 at 25
//   VideoAudio sound = read_video_audio("cam1.mov"); // mono floats at the track's rate
//   VideoFrameReader frames("cam1.mov");
//   while (frames.next(image, time)) ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "core/rational.hpp"
#include "core/timecode.hpp"

namespace swh::formats {

struct VideoStreamInfo {
  std::string codec;
  int width = 0, height = 0;
  Rational frame_rate;      // frames per second as the container states it
  std::int64_t frames = 0;  // as stated, or estimated from the duration
  double duration_s = 0;
};

struct VideoAudioInfo {
  std::string codec;
  int sample_rate = 0;
  int channels = 0;
  double duration_s = 0;
};

struct VideoInfo {
  std::string source;
  std::string container;  // "mov,mp4,m4a,3gp,3g2,mj2", "dv", ...
  std::optional<VideoStreamInfo> video;
  std::optional<VideoAudioInfo> audio;
  std::optional<std::string> timecode_text;  // "10:00:00:00" as the file records it
  std::string timecode_origin;               // "tmcd track", "container tag", "DV timecode pack"
  std::vector<std::string> warnings;

  // The recorded timecode at the video's frame rate (';' marks drop-frame); nullopt when the
  // file records none or its rate has no timecode — `timecode_problem()` says which.
  std::optional<Timecode> start_timecode() const;
  std::string timecode_problem() const;
};

// Throws swh::Error (not_found, format_error naming libavformat's complaint).
VideoInfo read_video_info(const std::string& path);

// The timecode pack of every frame of a DV file, in order; a frame without one is skipped and
// counted in `missing`.
struct DvTimecodes {
  std::vector<Timecode> frames;
  std::size_t missing = 0;
};
DvTimecodes read_dv_timecodes(const std::string& path);

struct VideoAudio {
  int sample_rate = 0;
  std::vector<float> mono;  // the channels averaged
};
// The first audio track, decoded; throws swh::Error (not_found) when the video has none.
VideoAudio read_video_audio(const std::string& path);

// Frames through OpenCV's FFmpeg backend, with their presentation times.
class VideoFrameReader {
 public:
  explicit VideoFrameReader(const std::string& path);
  // The next frame (BGR) and its time in seconds from the start of the stream; false at the end.
  bool next(cv::Mat& frame, double& time_s);
  std::int64_t index() const { return index_; }  // frames returned so far

 private:
  std::string path_;
  cv::VideoCapture capture_;
  std::int64_t index_ = 0;
};

}  // namespace swh::formats
