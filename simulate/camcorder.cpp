// Stick-figure rendering with OpenCV, encoded and muxed with libavcodec/libavformat.
#include "simulate/camcorder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
}

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "core/error.hpp"
#include "core/media_time.hpp"

namespace swh::simulate {
namespace {

constexpr int kAudioRate = 48000;

[[noreturn]] void fail(const std::string& path, const std::string& what, int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  ErrorPosition where;
  where.source = path;
  throw Error(Errc::io_error, what + ": " + text, where, "check that FFmpeg's MPEG-4 and PCM encoders are installed");
}

// Sends a frame (or nullptr to flush) and writes every packet the encoder gives back.
void encode(const std::string& path, AVFormatContext* format, AVCodecContext* codec, AVStream* stream, AVFrame* frame) {
  int rc = avcodec_send_frame(codec, frame);
  if (rc < 0) fail(path, "encoding failed", rc);
  AVPacket* packet = av_packet_alloc();
  while ((rc = avcodec_receive_packet(codec, packet)) >= 0) {
    av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    int written = av_interleaved_write_frame(format, packet);
    if (written < 0) {
      av_packet_free(&packet);
      fail(path, "writing a packet failed", written);
    }
  }
  av_packet_free(&packet);
}

}  // namespace

CamcorderTruth write_camcorder_take(const std::string& path, const motion::BvhMotion& motion,
                                    const std::vector<float>& speech, const Timecode& recorder_start,
                                    const CamcorderOptions& o, std::uint64_t seed) {
  CamcorderTruth truth;
  truth.offset_s = o.offset_s;
  truth.drift = o.drift;
  const double fps = o.rate.fps.to_double();
  const double recorder_seconds = frame_start_seconds(recorder_start.frame_count(), o.rate).to_double();
  // The camera is jam-synced: its label is the time of day at which its first frame is taken.
  truth.start = Timecode::from_frame_count(static_cast<std::int64_t>(std::llround((recorder_seconds + o.offset_s) * fps)), o.rate);
  double speech_seconds = static_cast<double>(speech.size()) / kAudioRate;
  truth.frames = static_cast<std::int64_t>(std::floor((speech_seconds - o.offset_s) * fps / (1 + o.drift))) - 1;
  if (truth.frames <= 0) throw Error(Errc::invalid_argument, "the take is shorter than the camera's start offset");

  AVFormatContext* raw = nullptr;
  int rc = avformat_alloc_output_context2(&raw, nullptr, "mov", path.c_str());
  if (rc < 0 || raw == nullptr) fail(path, "cannot create the MOV file", rc);
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> format(raw, [](AVFormatContext* f) {
    if (f->pb) avio_closep(&f->pb);
    avformat_free_context(f);
  });
  auto codec_context = [](const AVCodec* codec) {
    return std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)>(avcodec_alloc_context3(codec), [](AVCodecContext* c) { avcodec_free_context(&c); });
  };
  const AVCodec* video_codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  const AVCodec* audio_codec = avcodec_find_encoder(AV_CODEC_ID_PCM_S16LE);
  if (!video_codec || !audio_codec) throw Error(Errc::unsupported, "FFmpeg has no MPEG-4 or PCM encoder");
  auto video = codec_context(video_codec);
  video->width = o.width;
  video->height = o.height;
  video->pix_fmt = AV_PIX_FMT_YUV420P;
  video->time_base = AVRational{static_cast<int>(o.rate.fps.den), static_cast<int>(o.rate.fps.num)};
  video->framerate = AVRational{static_cast<int>(o.rate.fps.num), static_cast<int>(o.rate.fps.den)};
  video->gop_size = 12;
  video->bit_rate = 600000;
  if (format->oformat->flags & AVFMT_GLOBALHEADER) video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if ((rc = avcodec_open2(video.get(), video_codec, nullptr)) < 0) fail(path, "cannot open the video encoder", rc);
  AVStream* video_stream = avformat_new_stream(format.get(), nullptr);
  avcodec_parameters_from_context(video_stream->codecpar, video.get());
  video_stream->time_base = video->time_base;
  video_stream->avg_frame_rate = video->framerate;
  // The MOV muxer writes a tmcd track for a video stream with a timecode tag.
  av_dict_set(&video_stream->metadata, "timecode", truth.start.to_string().c_str(), 0);

  auto audio = codec_context(audio_codec);
  audio->sample_fmt = AV_SAMPLE_FMT_S16;
  audio->sample_rate = kAudioRate;
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  av_channel_layout_copy(&audio->ch_layout, &mono);
  audio->time_base = AVRational{1, kAudioRate};
  if ((rc = avcodec_open2(audio.get(), audio_codec, nullptr)) < 0) fail(path, "cannot open the audio encoder", rc);
  AVStream* audio_stream = avformat_new_stream(format.get(), nullptr);
  avcodec_parameters_from_context(audio_stream->codecpar, audio.get());
  audio_stream->time_base = audio->time_base;

  if ((rc = avio_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0) fail(path, "cannot open the file for writing", rc);
  if ((rc = avformat_write_header(format.get(), nullptr)) < 0) fail(path, "cannot write the MOV header", rc);

  AVFrame* picture = av_frame_alloc();
  picture->format = AV_PIX_FMT_YUV420P;
  picture->width = o.width;
  picture->height = o.height;
  av_frame_get_buffer(picture, 0);
  AVFrame* sound = av_frame_alloc();
  const int block = 1024;
  sound->format = AV_SAMPLE_FMT_S16;
  sound->sample_rate = kAudioRate;
  sound->nb_samples = block;
  av_channel_layout_copy(&sound->ch_layout, &mono);
  av_frame_get_buffer(sound, 0);

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> room(0.0, 0.003);
  motion::BvhPose pose;
  cv::Mat bgr(o.height, o.width, CV_8UC3), yuv;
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
  const std::int64_t audio_total = static_cast<std::int64_t>(static_cast<double>(truth.frames) / fps * kAudioRate);
  for (std::int64_t i = 0; i < truth.frames; ++i) {
    // What the camera sees at its i-th frame happened at this time of the recorder's clock.
    double t = o.offset_s + static_cast<double>(i) / fps * (1 + o.drift);
    std::size_t f = std::min(motion.frame_count - 1, static_cast<std::size_t>(std::max(0LL, std::llround((t - o.motion_start_s) / motion.frame_time_s))));
    motion::forward_kinematics(motion, f, pose);
    bgr.setTo(cv::Scalar(40, 40, 40));
    auto to_pixel = [&](const Eigen::Vector3d& p) {
      return cv::Point(static_cast<int>(o.width / 2 + (p.x() - centre_x) * pixels_per_unit), static_cast<int>(0.9 * o.height - (p.y() - bottom) * pixels_per_unit));
    };
    for (std::size_t j = 1; j < motion.joints.size(); ++j) {
      cv::line(bgr, to_pixel(pose.positions[static_cast<std::size_t>(motion.joints[j].parent)]), to_pixel(pose.positions[j]), cv::Scalar(230, 230, 230), 2, cv::LINE_AA);
    }
    cv::putText(bgr, add_frames(truth.start, i).to_string(), cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV_I420);
    av_frame_make_writable(picture);
    const std::uint8_t* planes[3] = {yuv.data, yuv.data + o.width * o.height, yuv.data + o.width * o.height * 5 / 4};
    for (int plane = 0; plane < 3; ++plane) {
      int w = plane == 0 ? o.width : o.width / 2, h = plane == 0 ? o.height : o.height / 2;
      for (int row = 0; row < h; ++row) std::memcpy(picture->data[plane] + row * picture->linesize[plane], planes[plane] + row * w, static_cast<std::size_t>(w));
    }
    picture->pts = i;
    encode(path, format.get(), video.get(), video_stream, picture);
    // The camera's microphone over the same span: the speech as the camera's clock hears it,
    // and the room.
    std::int64_t audio_due = std::min(audio_total, static_cast<std::int64_t>(static_cast<double>(i + 1) / fps * kAudioRate));
    while (audio_written + block <= audio_due) {
      av_frame_make_writable(sound);
      std::int16_t* samples = reinterpret_cast<std::int16_t*>(sound->data[0]);
      for (int k = 0; k < block; ++k) {
        double when = o.offset_s + static_cast<double>(audio_written + k) / kAudioRate * (1 + o.drift);
        std::size_t s = static_cast<std::size_t>(when * kAudioRate);
        double v = (s < speech.size() ? 0.6 * speech[s] : 0.0) + room(rng);
        samples[k] = static_cast<std::int16_t>(std::lrint(std::clamp(v, -1.0, 1.0) * 32767));
      }
      sound->pts = audio_written;
      encode(path, format.get(), audio.get(), audio_stream, sound);
      audio_written += block;
    }
  }
  encode(path, format.get(), video.get(), video_stream, nullptr);
  encode(path, format.get(), audio.get(), audio_stream, nullptr);
  av_frame_free(&picture);
  av_frame_free(&sound);
  if ((rc = av_write_trailer(format.get())) < 0) fail(path, "cannot finish the MOV file", rc);
  return truth;
}

}  // namespace swh::simulate
