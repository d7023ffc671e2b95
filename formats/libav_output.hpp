// What swh's libav writers share (video_writer.cpp, camera_file_writer.cpp): errors that name
// the file, contexts that free themselves, the encoder by name, and the loop that sends a frame
// and writes every packet it gives back. Inside swh_formats_video only.
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <memory>
#include <string>

#include "swh/error.hpp"

namespace swh::formats::libav {

[[noreturn]] inline void fail(const std::string& path, const std::string& what, int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  throw Error(Errc::io_error, what + ": " + text, ErrorPosition::of(path),
              code == AVERROR(ENOSPC)
                  ? "the disk is full: free space on it"
                  : "check that the folder is writable and FFmpeg (libavcodec) has the encoder");
}

struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
using CodecContext = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using Frame = std::unique_ptr<AVFrame, FrameDeleter>;

inline const AVCodec* encoder(const std::string& name, const std::string& path) {
  const AVCodec* codec = avcodec_find_encoder_by_name(name.c_str());
  if (!codec) {
    throw Error(Errc::unsupported, "FFmpeg has no " + name + " encoder", ErrorPosition::of(path),
                "install Debian's libavcodec59 with its encoders (scripts/bootstrap)");
  }
  return codec;
}

// Sends a frame (or nullptr to flush) and writes every packet the encoder gives back.
inline void encode(AVFormatContext* format, AVCodecContext* codec, AVStream* stream, AVFrame* frame,
                   const std::string& path) {
  int rc = avcodec_send_frame(codec, frame);
  if (rc < 0) fail(path, "encoding failed", rc);
  AVPacket* packet = av_packet_alloc();
  while ((rc = avcodec_receive_packet(codec, packet)) >= 0) {
    av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    const int written = av_interleaved_write_frame(format, packet);
    if (written < 0) {
      av_packet_free(&packet);
      fail(path, "writing a packet failed", written);
    }
  }
  av_packet_free(&packet);
  // EAGAIN: it wants more frames; EOF: flushed. Anything else lost packets.
  if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF) fail(path, "encoding failed", rc);
}

}  // namespace swh::formats::libav
