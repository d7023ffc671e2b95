#include "formats/camera_file_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <thread>

#include "formats/libav_output.hpp"
#include "swh/error.hpp"

namespace swh::formats {

struct CameraFileWriter::State {
  std::string path;
  CameraFileOptions options;
  AVFormatContext* format = nullptr;
  libav::CodecContext codec;  // none for MJPEG, which is stored as it came
  AVStream* stream = nullptr;
  libav::Frame picture;
  std::int64_t last_pts = -1;
  std::uint64_t frames = 0, bytes_on_disk = 0;
  bool finished = false;

  int sync_fd = -1;  // the file again, for fdatasync (libav's own descriptor is not exposed)

  ~State() {
    if (sync_fd >= 0) ::close(sync_fd);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  // Whatever the muxer holds goes to the file now; a write the disk refused is said here.
  void flush() {
    avio_flush(format->pb);
    if (format->pb->error < 0) libav::fail(path, "cannot write the recording", format->pb->error);
    bytes_on_disk = static_cast<std::uint64_t>(avio_tell(format->pb));
  }

  std::size_t frame_bytes() const {
    const auto pixels =
        static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height);
    return options.pixels == CameraPixels::yuyv422 ? 2 * pixels : pixels;
  }

  void fill_picture(std::span<const std::uint8_t> bytes) {
    if (const int rc = av_frame_make_writable(picture.get()); rc < 0)
      libav::fail(path, "out of memory", rc);
    const int w = options.width, h = options.height;
    if (options.pixels == CameraPixels::gray8) {
      for (int row = 0; row < h; ++row)
        std::memcpy(picture->data[0] + row * picture->linesize[0],
                    bytes.data() + static_cast<std::size_t>(row) * w, static_cast<std::size_t>(w));
      return;
    }
    // Y0 U Y1 V, a pair of pixels at a time, into the three planes of 4:2:2.
    for (int row = 0; row < h; ++row) {
      const std::uint8_t* in = bytes.data() + static_cast<std::size_t>(row) * 2 * w;
      std::uint8_t* y = picture->data[0] + row * picture->linesize[0];
      std::uint8_t* u = picture->data[1] + row * picture->linesize[1];
      std::uint8_t* v = picture->data[2] + row * picture->linesize[2];
      for (int pair = 0; pair < w / 2; ++pair, in += 4) {
        y[2 * pair] = in[0];
        u[pair] = in[1];
        y[2 * pair + 1] = in[2];
        v[pair] = in[3];
      }
    }
  }
};

CameraFileWriter::CameraFileWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
CameraFileWriter::CameraFileWriter(CameraFileWriter&&) noexcept = default;
CameraFileWriter& CameraFileWriter::operator=(CameraFileWriter&&) noexcept = default;
CameraFileWriter::~CameraFileWriter() = default;

CameraFileWriter CameraFileWriter::open(const std::string& path, const CameraFileOptions& o) {
  if (o.width <= 0 || o.height <= 0 || (o.pixels == CameraPixels::yuyv422 && o.width % 2) ||
      !(o.fps > 0)) {
    throw Error(Errc::unsupported,
                "a camera file needs a positive size and rate (an even width for YUYV), not " +
                    std::to_string(o.width) + "x" + std::to_string(o.height),
                ErrorPosition::of(path), "check the camera's settings");
  }
  if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
  auto s = std::make_unique<State>();
  s->path = path;
  s->options = o;
  int rc = avformat_alloc_output_context2(&s->format, nullptr, "matroska", path.c_str());
  if (rc < 0 || !s->format) libav::fail(path, "cannot create the Matroska file", rc);
  s->format->flags |= AVFMT_FLAG_FLUSH_PACKETS;
  if (!o.camera.empty()) av_dict_set(&s->format->metadata, "title", o.camera.c_str(), 0);
  s->stream = avformat_new_stream(s->format, nullptr);
  s->stream->time_base = AVRational{1, 1000};
  const AVRational rate = av_d2q(o.fps, 100000);
  s->stream->avg_frame_rate = rate;
  if (o.pixels == CameraPixels::mjpeg) {
    AVCodecParameters* p = s->stream->codecpar;
    p->codec_type = AVMEDIA_TYPE_VIDEO;
    p->codec_id = AV_CODEC_ID_MJPEG;
    p->width = o.width;
    p->height = o.height;
  } else {
    const AVCodec* ffv1 = libav::encoder("ffv1", path);
    s->codec.reset(avcodec_alloc_context3(ffv1));
    AVCodecContext* c = s->codec.get();
    c->width = o.width;
    c->height = o.height;
    c->pix_fmt = o.pixels == CameraPixels::gray8 ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_YUV422P;
    c->time_base = AVRational{1, 1000};
    c->framerate = rate;
    c->gop_size = 1;  // every frame stands alone: a damaged one costs only itself
    c->thread_count = o.threads > 0
                          ? o.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    // Version 3: slices encoded in parallel, each with a CRC, so that a damaged slice is found.
    av_opt_set(c->priv_data, "slices", "16", 0);
    av_opt_set(c->priv_data, "slicecrc", "1", 0);
    av_opt_set_int(c, "level", 3, AV_OPT_SEARCH_CHILDREN);
    if (s->format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if ((rc = avcodec_open2(c, ffv1, nullptr)) < 0) libav::fail(path, "cannot open FFV1", rc);
    avcodec_parameters_from_context(s->stream->codecpar, c);
    s->picture.reset(av_frame_alloc());
    s->picture->format = c->pix_fmt;
    s->picture->width = o.width;
    s->picture->height = o.height;
    if ((rc = av_frame_get_buffer(s->picture.get(), 0)) < 0) libav::fail(path, "out of memory", rc);
  }
  if (!o.timecode.empty()) av_dict_set(&s->stream->metadata, "timecode", o.timecode.c_str(), 0);
  if (!o.bayer_pattern.empty())
    av_dict_set(&s->stream->metadata, "bayer_pattern", o.bayer_pattern.c_str(), 0);

  if ((rc = avio_open(&s->format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0)
    libav::fail(path, "cannot open the file for writing", rc);
  AVDictionary* muxer = nullptr;
  av_dict_set(&muxer, "cluster_time_limit", "1000", 0);
  rc = avformat_write_header(s->format, &muxer);
  av_dict_free(&muxer);
  if (rc < 0) libav::fail(path, "cannot write the Matroska header", rc);
  s->flush();
  return CameraFileWriter(std::move(s));
}

void CameraFileWriter::write(std::span<const std::uint8_t> frame, std::int64_t time_ns) {
  State& s = *state_;
  if (s.options.pixels != CameraPixels::mjpeg && frame.size() < s.frame_bytes()) {
    throw Error(Errc::invalid_argument,
                "a frame of " + std::to_string(frame.size()) + " bytes where " +
                    std::to_string(s.frame_bytes()) + " were expected",
                ErrorPosition::of(s.path), "give frames of the size the file was opened with");
  }
  // Frames keep their own times, to the millisecond; two within one get consecutive ones.
  const std::int64_t pts = std::max(s.last_pts + 1, (time_ns + 500'000) / 1'000'000);
  s.last_pts = pts;
  if (s.codec) {
    s.fill_picture(frame);
    s.picture->pts = pts;
    libav::encode(s.format, s.codec.get(), s.stream, s.picture.get(), s.path);
  } else {
    AVPacket* packet = av_packet_alloc();
    if (av_new_packet(packet, static_cast<int>(frame.size())) < 0) {
      av_packet_free(&packet);
      libav::fail(s.path, "out of memory", AVERROR(ENOMEM));
    }
    std::memcpy(packet->data, frame.data(), frame.size());
    packet->pts = packet->dts = pts;
    packet->flags |= AV_PKT_FLAG_KEY;
    packet->stream_index = s.stream->index;
    const int rc = av_write_frame(s.format, packet);
    av_packet_free(&packet);
    if (rc < 0) libav::fail(s.path, "writing a frame failed", rc);
  }
  ++s.frames;
  s.flush();
}

void CameraFileWriter::sync_to_disk() {
  State& s = *state_;
  if (s.sync_fd < 0) s.sync_fd = ::open(s.path.c_str(), O_RDONLY | O_CLOEXEC);
  if (s.sync_fd < 0 || ::fdatasync(s.sync_fd) != 0) {
    throw Error(Errc::io_error,
                std::string("cannot flush the recording to disk: ") + std::strerror(errno),
                ErrorPosition::of(s.path), "check the disk");
  }
}

void CameraFileWriter::finish() {
  State& s = *state_;
  if (s.finished) return;
  s.finished = true;
  if (s.codec) libav::encode(s.format, s.codec.get(), s.stream, nullptr, s.path);
  const int rc = av_write_trailer(s.format);
  if (rc < 0) libav::fail(s.path, "cannot finish the Matroska file", rc);
  s.flush();
  avio_closep(&s.format->pb);
  sync_to_disk();
}

std::uint64_t CameraFileWriter::bytes_written() const {
  return state_->bytes_on_disk;
}

std::uint64_t CameraFileWriter::frames_written() const {
  return state_->frames;
}

}  // namespace swh::formats
