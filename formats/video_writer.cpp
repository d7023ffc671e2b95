// Video files encoded and muxed with libavcodec/libavformat.
#include "formats/video_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include "formats/libav_output.hpp"
#include "swh/error.hpp"

namespace swh::formats {
using libav::CodecContext;
using libav::encoder;
using libav::fail;
using libav::Frame;

struct VideoWriter::State {
  std::string path;
  VideoWriterOptions options;
  AVFormatContext* format = nullptr;
  CodecContext video, audio;
  AVStream* video_stream = nullptr;
  AVStream* audio_stream = nullptr;
  Frame picture, sound;
  cv::Mat yuv;
  std::vector<float> pending;  // audio not yet a whole encoder frame
  std::int64_t frames = 0, samples = 0;
  int audio_block = 1024;
  bool finished = false;

  ~State() {
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
    if (!finished) {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  }

  void encode(AVCodecContext* codec, AVStream* stream, AVFrame* frame) {
    libav::encode(format, codec, stream, frame, path);
  }

  void encode_audio_block(const float* values) {
    if (const int rc = av_frame_make_writable(sound.get()); rc < 0) fail(path, "out of memory", rc);
    switch (audio->sample_fmt) {
      case AV_SAMPLE_FMT_S16: {
        auto* out = reinterpret_cast<std::int16_t*>(sound->data[0]);
        for (int k = 0; k < audio_block; ++k)
          out[k] = static_cast<std::int16_t>(
              std::lrint(std::clamp(static_cast<double>(values[k]), -1.0, 1.0) * 32767));
        break;
      }
      default:  // FLT or FLTP: one channel lies the same way in both
        std::memcpy(sound->data[0], values, sizeof(float) * static_cast<std::size_t>(audio_block));
    }
    sound->pts = samples;
    samples += audio_block;
    encode(audio.get(), audio_stream, sound.get());
  }
};

VideoWriter::VideoWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;
VideoWriter::~VideoWriter() = default;

VideoWriter VideoWriter::open(const std::string& path, const VideoWriterOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2 || o.fps_num <= 0 ||
      o.fps_den <= 0) {
    throw Error(Errc::unsupported,
                "a video needs an even width and height and a positive rate, not " +
                    std::to_string(o.width) + "x" + std::to_string(o.height),
                ErrorPosition::of(path), "give even sizes");
  }
  // libav's encoders report their settings and statistics on stderr: only errors are news.
  if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
  auto s = std::make_unique<State>();
  s->path = path;
  s->options = o;
  int rc = avformat_alloc_output_context2(&s->format, nullptr, o.container.c_str(), path.c_str());
  if (rc < 0 || !s->format) fail(path, "cannot create the " + o.container + " file", rc);
  s->finished = true;  // nothing on disk yet to remove

  const AVCodec* video_codec = encoder(o.video_codec, path);
  s->video.reset(avcodec_alloc_context3(video_codec));
  AVCodecContext* v = s->video.get();
  v->width = o.width;
  v->height = o.height;
  v->pix_fmt = AV_PIX_FMT_YUV420P;
  v->time_base = AVRational{o.fps_den, o.fps_num};
  v->framerate = AVRational{o.fps_num, o.fps_den};
  v->gop_size = 12;
  if (o.video_codec == "libx264") {
    av_opt_set(v->priv_data, "preset", "veryfast", 0);
    av_opt_set(v->priv_data, "crf", "23", 0);
  } else if (o.video_codec == "libvpx") {
    // A copy made while an analyst waits for it: libvpx's fastest settings.
    av_opt_set(v->priv_data, "deadline", "realtime", 0);
    av_opt_set(v->priv_data, "cpu-used", "8", 0);
    v->bit_rate = o.bit_rate;
  } else {
    v->bit_rate = o.bit_rate;
  }
  if (s->format->oformat->flags & AVFMT_GLOBALHEADER) v->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if ((rc = avcodec_open2(v, video_codec, nullptr)) < 0)
    fail(path, "cannot open the " + o.video_codec + " encoder", rc);
  s->video_stream = avformat_new_stream(s->format, nullptr);
  avcodec_parameters_from_context(s->video_stream->codecpar, v);
  s->video_stream->time_base = v->time_base;
  s->video_stream->avg_frame_rate = v->framerate;
  // The MOV muxer writes a tmcd track for a video stream with a timecode tag.
  if (!o.timecode.empty())
    av_dict_set(&s->video_stream->metadata, "timecode", o.timecode.c_str(), 0);

  const AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  if (!o.audio_codec.empty()) {
    const AVCodec* audio_codec = encoder(o.audio_codec, path);
    s->audio.reset(avcodec_alloc_context3(audio_codec));
    AVCodecContext* a = s->audio.get();
    a->sample_fmt = audio_codec->sample_fmts ? audio_codec->sample_fmts[0] : AV_SAMPLE_FMT_S16;
    if (a->sample_fmt != AV_SAMPLE_FMT_S16 && a->sample_fmt != AV_SAMPLE_FMT_FLT &&
        a->sample_fmt != AV_SAMPLE_FMT_FLTP) {
      throw Error(Errc::unsupported,
                  "the " + o.audio_codec + " encoder wants samples swh does not write",
                  ErrorPosition::of(path), "use pcm_s16le or aac");
    }
    a->sample_rate = o.audio_rate;
    av_channel_layout_copy(&a->ch_layout, &mono);
    a->time_base = AVRational{1, o.audio_rate};
    a->bit_rate = 96000;
    if (s->format->oformat->flags & AVFMT_GLOBALHEADER) a->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if ((rc = avcodec_open2(a, audio_codec, nullptr)) < 0)
      fail(path, "cannot open the " + o.audio_codec + " encoder", rc);
    s->audio_stream = avformat_new_stream(s->format, nullptr);
    avcodec_parameters_from_context(s->audio_stream->codecpar, a);
    s->audio_stream->time_base = a->time_base;
    if (a->frame_size > 0) s->audio_block = a->frame_size;
    s->sound.reset(av_frame_alloc());
    s->sound->format = a->sample_fmt;
    s->sound->sample_rate = o.audio_rate;
    s->sound->nb_samples = s->audio_block;
    av_channel_layout_copy(&s->sound->ch_layout, &mono);
    if ((rc = av_frame_get_buffer(s->sound.get(), 0)) < 0) fail(path, "out of memory", rc);
  }

  if ((rc = avio_open(&s->format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0)
    fail(path, "cannot open the file for writing", rc);
  s->finished = false;
  AVDictionary* muxer = nullptr;
  // The index first, so that a browser plays an MP4 before it has all of it.
  if (o.container == "mp4") av_dict_set(&muxer, "movflags", "+faststart", 0);
  rc = avformat_write_header(s->format, &muxer);
  av_dict_free(&muxer);
  if (rc < 0) fail(path, "cannot write the " + o.container + " header", rc);

  s->picture.reset(av_frame_alloc());
  s->picture->format = AV_PIX_FMT_YUV420P;
  s->picture->width = o.width;
  s->picture->height = o.height;
  if ((rc = av_frame_get_buffer(s->picture.get(), 0)) < 0) fail(path, "out of memory", rc);
  return VideoWriter(std::move(s));
}

void VideoWriter::write_frame(const cv::Mat& bgr) {
  State& s = *state_;
  const int w = s.options.width, h = s.options.height;
  if (bgr.cols != w || bgr.rows != h || bgr.type() != CV_8UC3) {
    throw Error(Errc::invalid_argument,
                "a frame of " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                    " for a video of " + std::to_string(w) + "x" + std::to_string(h),
                ErrorPosition::of(s.path), "draw frames of the video's size, 8-bit BGR");
  }
  cv::cvtColor(bgr, s.yuv, cv::COLOR_BGR2YUV_I420);
  if (const int rc = av_frame_make_writable(s.picture.get()); rc < 0)
    fail(s.path, "out of memory", rc);
  const std::uint8_t* planes[3] = {s.yuv.data, s.yuv.data + w * h, s.yuv.data + w * h * 5 / 4};
  for (int plane = 0; plane < 3; ++plane) {
    const int pw = plane == 0 ? w : w / 2, ph = plane == 0 ? h : h / 2;
    for (int row = 0; row < ph; ++row)
      std::memcpy(s.picture->data[plane] + row * s.picture->linesize[plane],
                  planes[plane] + row * pw, static_cast<std::size_t>(pw));
  }
  s.picture->pts = s.frames++;
  s.encode(s.video.get(), s.video_stream, s.picture.get());
}

void VideoWriter::write_audio(std::span<const float> samples) {
  State& s = *state_;
  if (!s.audio) return;
  s.pending.insert(s.pending.end(), samples.begin(), samples.end());
  const auto block = static_cast<std::size_t>(s.audio_block);
  std::size_t used = 0;
  for (; used + block <= s.pending.size(); used += block)
    s.encode_audio_block(s.pending.data() + used);
  s.pending.erase(s.pending.begin(), s.pending.begin() + static_cast<std::ptrdiff_t>(used));
}

void VideoWriter::finish() {
  State& s = *state_;
  if (s.finished) return;
  if (s.audio && !s.pending.empty()) {
    s.pending.resize(static_cast<std::size_t>(s.audio_block), 0.0f);
    s.encode_audio_block(s.pending.data());
    s.pending.clear();
  }
  s.encode(s.video.get(), s.video_stream, nullptr);
  if (s.audio) s.encode(s.audio.get(), s.audio_stream, nullptr);
  const int rc = av_write_trailer(s.format);
  if (rc < 0) fail(s.path, "cannot finish the " + s.options.container + " file", rc);
  avio_closep(&s.format->pb);
  s.finished = true;
}

}  // namespace swh::formats
