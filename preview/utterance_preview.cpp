// Preview videos of synthesized utterances.
#include "preview/utterance_preview.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <regex>

#include "formats/video_writer.hpp"
#include "motion/forward_kinematics.hpp"
#include "swh/error.hpp"

namespace swh::preview {
namespace {

const cv::Scalar kBackground(240, 244, 244), kBody(165, 110, 59), kHand(30, 105, 210);
const cv::Scalar kPhrase(165, 110, 59), kWord(201, 169, 138), kPeak(40, 39, 214),
    kStroke(31, 31, 31), kCursor(75, 25, 230), kText(34, 34, 34);
constexpr int kTimelineHeight = 110;

// Where the skeleton is drawn: the front view (x right, y up) of every joint over the whole
// motion, fitted into the area above the timeline.
struct Projection {
  double scale = 1, x0 = 0, y0 = 0;
  int left = 0, bottom = 0;
  cv::Point operator()(const Eigen::Vector3d& p) const {
    return {static_cast<int>(std::lround(left + (p.x() - x0) * scale)),
            static_cast<int>(std::lround(bottom - (p.y() - y0) * scale))};
  }
};

Projection fit(const formats::BvhMotion& motion, int width, int height) {
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  motion::BvhPose pose;
  const std::size_t step = std::max<std::size_t>(1, motion.frame_count / 50);
  for (std::size_t f = 0; f < motion.frame_count; f += step) {
    motion::forward_kinematics(motion, f, pose);
    for (const Eigen::Vector3d& p : pose.positions) {
      lo_x = std::min(lo_x, p.x());
      hi_x = std::max(hi_x, p.x());
      lo_y = std::min(lo_y, p.y());
      hi_y = std::max(hi_y, p.y());
    }
  }
  const int area = height - kTimelineHeight - 60;  // the title above
  Projection p;
  p.scale =
      std::min(0.9 * area / std::max(1e-9, hi_y - lo_y), 0.9 * width / std::max(1e-9, hi_x - lo_x));
  p.x0 = (lo_x + hi_x) / 2;
  p.y0 = lo_y;
  p.left = width / 2;
  p.bottom = 50 + area - static_cast<int>(0.05 * area);
  return p;
}

class TimelineStrip {
 public:
  TimelineStrip(const nlohmann::json& timeline, int width, int top)
      : timeline_(timeline),
        width_(width),
        top_(top),
        duration_(std::max(1e-3, timeline.value("duration_s", 0.0))) {}

  int x(double t) const {
    return static_cast<int>(std::lround(90 + t / duration_ * (width_ - 100)));
  }

  void draw(cv::Mat& frame, double now) const {
    cv::rectangle(frame, {0, top_}, {width_, frame.rows}, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::line(frame, {0, top_}, {width_, top_}, cv::Scalar(200, 200, 200), 1);
    const char* tracks[] = {"phrases", "words", "peaks"};
    for (int i = 0; i < 3; ++i) label(frame, tracks[i], {8, row(i) + 14}, cv::Scalar(85, 85, 85));
    for (const nlohmann::json& p : timeline_.at("phrases")) {
      bar(frame, 0, p.value("start_s", 0.0), p.value("end_s", 0.0), kPhrase, p.value("text", ""));
      for (const nlohmann::json& w : p.value("words", nlohmann::json::array()))
        bar(frame, 1, w.value("start_s", 0.0), w.value("end_s", 0.0), kWord, w.value("text", ""));
      for (const nlohmann::json& peak : p.value("pitch_peaks_s", nlohmann::json::array()))
        cv::rectangle(frame, {x(peak.get<double>()) - 1, row(2)},
                      {x(peak.get<double>()) + 1, row(2) + 20}, kPeak, cv::FILLED);
      const nlohmann::json gesture = p.value("gesture", nlohmann::json::object());
      if (gesture.contains("stroke")) {
        const int at = x(gesture["stroke"].get<double>());
        cv::rectangle(frame, {at - 1, row(2)}, {at + 1, row(2) + 9}, kStroke, cv::FILLED);
      }
    }
    for (int s = 0; s <= static_cast<int>(duration_); ++s)
      label(frame, std::to_string(s) + " s", {x(s) + 2, row(3) + 12}, cv::Scalar(120, 120, 120));
    cv::rectangle(frame, {x(now) - 1, top_}, {x(now) + 1, frame.rows}, kCursor, cv::FILLED);
  }

  // The text of the phrase being spoken at `now` (or the last one begun).
  std::string phrase_at(double now) const {
    std::string text;
    for (const nlohmann::json& p : timeline_.at("phrases"))
      if (p.value("start_s", 0.0) <= now + 0.2) text = p.value("text", "");
    return text;
  }

 private:
  int row(int i) const { return top_ + 6 + i * 26; }
  static void label(cv::Mat& frame, const std::string& text, cv::Point at, cv::Scalar colour) {
    cv::putText(frame, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.42, colour, 1, cv::LINE_AA);
  }
  void bar(cv::Mat& frame, int track, double from, double to, cv::Scalar colour,
           const std::string& text) const {
    const cv::Rect box(x(from), row(track), std::max(1, x(to) - x(from)), 20);
    cv::rectangle(frame, box, colour, cv::FILLED);
    // The label is clipped to its bar; a bar outside the picture (a timeline whose phrases run
    // past its duration) has none.
    const cv::Rect visible = box & cv::Rect(0, 0, frame.cols, frame.rows);
    if (visible.empty()) return;
    cv::Mat inside = frame(visible);
    cv::putText(inside, text, {3, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }

  const nlohmann::json& timeline_;
  int width_, top_;
  double duration_;
};

}  // namespace

namespace {

void render(const formats::BvhMotion& motion, std::span<const float> speech, int sample_rate,
            const nlohmann::json& timeline, const std::string& path,
            const PreviewOptions& options) {
  if (motion.frame_count == 0 || motion.joints.empty()) {
    throw Error(Errc::invalid_argument, "the utterance's motion has no frames",
                ErrorPosition::of(path), "give the BVH swh synth wrote");
  }
  if (!timeline.contains("phrases") || !timeline["phrases"].is_array() ||
      timeline["phrases"].empty()) {
    throw Error(Errc::invalid_argument, "the timeline has no phrases", ErrorPosition::of(path),
                "give the utterance.json swh synth wrote");
  }
  const int w = options.width, h = options.height;
  formats::VideoWriterOptions video;
  video.container = "mp4";
  video.video_codec = "libx264";
  video.audio_codec = "aac";
  video.width = w;
  video.height = h;
  video.fps_num = options.fps;
  video.audio_rate = sample_rate;
  formats::VideoWriter out = formats::VideoWriter::open(path, video);

  const Projection project = fit(motion, w, h);
  const TimelineStrip strip(timeline, w, h - kTimelineHeight);
  const std::regex hand("hand|finger|thumb|wrist", std::regex::icase);
  std::vector<bool> on_hand(motion.joints.size());
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const int parent = motion.joints[j].parent;
    on_hand[j] = std::regex_search(motion.joints[j].name, hand) ||
                 (parent >= 0 &&
                  std::regex_search(motion.joints[static_cast<std::size_t>(parent)].name, hand));
  }
  const double duration = std::max(static_cast<double>(speech.size()) / sample_rate,
                                   static_cast<double>(motion.frame_count) * motion.frame_time_s);
  const auto frames = static_cast<std::int64_t>(std::ceil(duration * options.fps));
  cv::Mat frame(h, w, CV_8UC3);
  motion::BvhPose pose;
  std::size_t audio_done = 0;
  for (std::int64_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / options.fps;
    const auto f = std::min<std::size_t>(
        motion.frame_count - 1, static_cast<std::size_t>(std::lround(t / motion.frame_time_s)));
    motion::forward_kinematics(motion, f, pose);
    frame.setTo(kBackground);
    cv::line(frame, {0, project.bottom}, {w, project.bottom}, cv::Scalar(200, 200, 200), 1);
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
      const int parent = motion.joints[j].parent;
      if (parent < 0) continue;
      cv::line(frame, project(pose.positions[static_cast<std::size_t>(parent)]),
               project(pose.positions[j]), on_hand[j] ? kHand : kBody, 5, cv::LINE_AA);
    }
    cv::putText(frame, strip.phrase_at(t), {20, 36}, cv::FONT_HERSHEY_SIMPLEX, 0.8, kText, 2,
                cv::LINE_AA);
    char clock[32];
    std::snprintf(clock, sizeof clock, "%.2f s", t);
    cv::putText(frame, clock, {w - 110, 36}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kText, 1, cv::LINE_AA);
    strip.draw(frame, t);
    out.write_frame(frame);
    const auto due =
        std::min(speech.size(), static_cast<std::size_t>(std::llround(static_cast<double>(i + 1) /
                                                                      options.fps * sample_rate)));
    if (due > audio_done) {
      out.write_audio(speech.subspan(audio_done, due - audio_done));
      audio_done = due;
    }
  }
  out.finish();
}

}  // namespace

void write_utterance_preview(const formats::BvhMotion& motion, std::span<const float> speech,
                             int sample_rate, const nlohmann::json& timeline,
                             const std::string& path, const PreviewOptions& options) {
  try {
    render(motion, speech, sample_rate, timeline, path, options);
  } catch (const nlohmann::json::exception& e) {
    throw Error(Errc::invalid_argument,
                std::string("the timeline is not as swh synth writes it: ") + e.what(),
                ErrorPosition::of(path), "give the utterance.json swh synth wrote");
  }
}

}  // namespace swh::preview
