// A browser's copy of a video: decoded by OpenCV (FFmpeg), re-encoded by VideoWriter.
#include "formats/browser_video.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "formats/video.hpp"
#include "formats/video_writer.hpp"
#include "swh/error.hpp"

namespace swh::formats {

void write_browser_video(const std::string& source, const std::string& out,
                         const BrowserVideoOptions& options) {
  const VideoInfo info = read_video_info(source);
  if (!info.video || info.video->width <= 0 || info.video->height <= 0)
    throw Error(Errc::format_error, "the file has no video stream to show",
                ErrorPosition::of(source), "check it with `swh probe`");
  Rational rate = info.video->frame_rate;
  if (rate.num <= 0 || rate.den <= 0) rate = Rational{25, 1};
  const double fps = rate.to_double();
  const double scale = std::min(1.0, static_cast<double>(options.max_width) / info.video->width);
  // Even sizes: the encoder's 4:2:0 chroma halves both.
  auto even = [&](int size) {
    return std::max(2, static_cast<int>(std::lround(size * scale / 2)) * 2);
  };
  VideoWriterOptions o;
  o.container = "webm";
  o.video_codec = "libvpx";
  o.audio_codec = "";
  o.width = even(info.video->width);
  o.height = even(info.video->height);
  o.fps_num = static_cast<int>(rate.num);
  o.fps_den = static_cast<int>(rate.den);
  o.bit_rate = options.bit_rate;
  const std::string partial = out + ".partial";
  VideoWriter writer = VideoWriter::open(partial, o);
  VideoFrameReader reader(source);
  // A damaged timestamp far past the stream's end must not fill the copy with repeats: no slot
  // lies more than a second past what the file says it holds.
  const std::int64_t last_slot =
      std::max<std::int64_t>(info.video->frames,
                             std::llround(std::max(0.0, info.video->duration_s) * fps)) +
      std::llround(fps);
  cv::Mat frame, scaled, last;
  double time_s = 0;
  std::int64_t written = 0;  // the copy's frame k is shown at k / fps
  while (reader.next(frame, time_s)) {
    cv::resize(frame, scaled, cv::Size(o.width, o.height), 0, 0, cv::INTER_AREA);
    auto slot = static_cast<std::int64_t>(std::floor(time_s * fps + 0.5));
    if (!std::isfinite(time_s) || slot > last_slot) slot = written;
    // A gap (frames the camera dropped) shows the frame before it; a frame whose slot is
    // already written is only kept for the next gap.
    for (; written < slot; ++written) writer.write_frame(last.empty() ? scaled : last);
    if (written == slot) {
      writer.write_frame(scaled);
      ++written;
    }
    scaled.copyTo(last);
  }
  if (last.empty())
    throw Error(Errc::format_error, "no frame of the video could be decoded",
                ErrorPosition::of(source), "check it with `swh probe`");
  writer.finish();
  std::error_code ec;
  std::filesystem::rename(partial, out, ec);
  if (ec)
    throw Error(Errc::io_error, "cannot put the browser's copy in place: " + ec.message(),
                ErrorPosition::of(out), "check that the store's folder is writable");
}

}  // namespace swh::formats
