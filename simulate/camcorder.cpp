// Stick-figure rendering with OpenCV, encoded and muxed by formats::VideoWriter.
#include "simulate/camcorder.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/media_time.hpp"
#include "formats/video_writer.hpp"
#include "motion/forward_kinematics.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

constexpr int kAudioRate = 48000;

}  // namespace

CamcorderTruth write_camcorder_take(const std::string& path, const formats::BvhMotion& motion,
                                    const std::vector<float>& speech,
                                    const Timecode& recorder_start, const CamcorderOptions& o,
                                    std::uint64_t seed) {
  CamcorderTruth truth;
  truth.offset_s = o.offset_s;
  truth.drift = o.drift;
  const double fps = o.rate.fps.to_double();
  const double recorder_seconds =
      frame_start_seconds(recorder_start.frame_count(), o.rate).to_double();
  // The camera is jam-synced: its label is the time of day at which its first frame is taken.
  truth.start = Timecode::from_frame_count(
      static_cast<std::int64_t>(std::llround((recorder_seconds + o.offset_s) * fps)), o.rate);
  double speech_seconds = static_cast<double>(speech.size()) / kAudioRate;
  truth.frames =
      static_cast<std::int64_t>(std::floor((speech_seconds - o.offset_s) * fps / (1 + o.drift))) -
      1;
  if (truth.frames <= 0)
    throw Error(Errc::invalid_argument, "the take is shorter than the camera's start offset");

  formats::VideoWriterOptions video;
  video.container = "mov";
  video.video_codec = "mpeg4";
  video.audio_codec = "pcm_s16le";
  video.width = o.width;
  video.height = o.height;
  video.fps_num = static_cast<int>(o.rate.fps.num);
  video.fps_den = static_cast<int>(o.rate.fps.den);
  video.audio_rate = kAudioRate;
  video.timecode = truth.start.to_string();
  formats::VideoWriter out = formats::VideoWriter::open(path, video);

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> room(0.0, 0.003);
  motion::BvhPose pose;
  cv::Mat bgr(o.height, o.width, CV_8UC3);
  // Scale the figure to the frame from its first pose.
  motion::forward_kinematics(motion, 0, pose);
  double top = -1e300, bottom = 1e300;
  for (const Eigen::Vector3d& p : pose.positions) {
    top = std::max(top, p.y());
    bottom = std::min(bottom, p.y());
  }
  const double pixels_per_unit = 0.8 * o.height / std::max(1e-9, top - bottom);
  const double centre_x = pose.positions[0].x();
  std::int64_t audio_written = 0;
  const std::int64_t audio_total =
      static_cast<std::int64_t>(static_cast<double>(truth.frames) / fps * kAudioRate);
  std::vector<float> heard;
  for (std::int64_t i = 0; i < truth.frames; ++i) {
    // What the camera sees at its i-th frame happened at this time of the recorder's clock.
    double t = o.offset_s + static_cast<double>(i) / fps * (1 + o.drift);
    std::size_t f = std::min(motion.frame_count - 1,
                             static_cast<std::size_t>(std::max(
                                 0LL, std::llround((t - o.motion_start_s) / motion.frame_time_s))));
    motion::forward_kinematics(motion, f, pose);
    bgr.setTo(cv::Scalar(40, 40, 40));
    auto to_pixel = [&](const Eigen::Vector3d& p) {
      return cv::Point(static_cast<int>(o.width / 2 + (p.x() - centre_x) * pixels_per_unit),
                       static_cast<int>(0.9 * o.height - (p.y() - bottom) * pixels_per_unit));
    };
    for (std::size_t j = 1; j < motion.joints.size(); ++j) {
      cv::line(bgr, to_pixel(pose.positions[static_cast<std::size_t>(motion.joints[j].parent)]),
               to_pixel(pose.positions[j]), cv::Scalar(230, 230, 230), 2, cv::LINE_AA);
    }
    cv::putText(bgr, add_frames(truth.start, i).to_string(), cv::Point(8, 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    out.write_frame(bgr);
    // The camera's microphone over the same span: the speech as the camera's clock hears it,
    // and the room.
    const std::int64_t audio_due = std::min(
        audio_total, static_cast<std::int64_t>(static_cast<double>(i + 1) / fps * kAudioRate));
    heard.clear();
    for (; audio_written < audio_due; ++audio_written) {
      const double when =
          o.offset_s + static_cast<double>(audio_written) / kAudioRate * (1 + o.drift);
      const auto s = static_cast<std::size_t>(when * kAudioRate);
      heard.push_back(static_cast<float>((s < speech.size() ? 0.6 * speech[s] : 0.0) + room(rng)));
    }
    out.write_audio(heard);
  }
  out.finish();
  return truth;
}

}  // namespace swh::simulate
