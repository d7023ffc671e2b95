// Video facts, timecode and audio through libavformat/libavcodec; frames through OpenCV.
#include "formats/video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

#include <filesystem>
#include <memory>
#include <mutex>

#include "core/text_encoding.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

ErrorPosition in_file(const std::string& path) {
  ErrorPosition where;
  where.source = path;
  return where;
}

std::string av_error(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct FormatCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
using Format = std::unique_ptr<AVFormatContext, FormatCloser>;

// Libraries do not print: FFmpeg's own log (duration estimates, decoder chatter) is silenced;
// what matters reaches the caller as swh::Error or in VideoInfo::warnings.
void quiet_ffmpeg() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_QUIET); });
}

Format open_format(const std::string& path) {
  quiet_ffmpeg();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(Errc::not_found, "no such file", in_file(path), "check the path");
  AVFormatContext* raw = nullptr;
  int rc = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (rc < 0)
    throw Error(Errc::format_error, "libavformat cannot read it: " + av_error(rc), in_file(path),
                "swh reads the video formats FFmpeg reads (MOV, MP4, MXF, AVI, DV, ...)");
  Format format(raw);
  rc = avformat_find_stream_info(raw, nullptr);
  if (rc < 0)
    throw Error(Errc::format_error, "libavformat finds no streams: " + av_error(rc), in_file(path),
                "the file may be truncated");
  return format;
}

const char* tag(AVDictionary* metadata, const char* key) {
  AVDictionaryEntry* entry = av_dict_get(metadata, key, nullptr, 0);
  return entry ? entry->value : nullptr;
}

// libavformat hands a tag over as the file holds it, in whatever encoding its writer used.
std::string tag_text(const char* value, std::string_view where,
                     std::vector<std::string>& warnings) {
  if (is_utf8(value)) return value;
  warnings.push_back("the timecode tag of the " + std::string(where) +
                     " is not UTF-8 and was read as Windows-1252");
  return windows1252_to_utf8(value);
}

int bcd(std::uint8_t byte, int tens_mask) {
  return ((byte >> 4) & tens_mask) * 10 + (byte & 0x0f);
}

// The first timecode pack (id 0x13) in the subcode blocks of one DV DIF frame. Blocks are 80
// bytes; a subcode block has section type 1 in the top 3 bits of its first byte and carries six
// 8-byte sync blocks, each a 3-byte id and a 5-byte pack.
std::optional<std::array<int, 5>> dv_timecode_pack(const std::uint8_t* data, int size) {
  for (int block = 0; block + 80 <= size; block += 80) {
    if (((data[block] >> 5) & 7) != 1) continue;
    for (int ssyb = 0; ssyb < 6; ++ssyb) {
      const std::uint8_t* pack = data + block + 3 + 8 * ssyb + 3;
      if (pack[0] != 0x13) continue;
      if (pack[1] == 0xff && pack[2] == 0xff) continue;  // an empty pack
      return std::array<int, 5>{bcd(pack[4], 0x3), bcd(pack[3], 0x7), bcd(pack[2], 0x7),
                                bcd(pack[1], 0x3), (pack[1] >> 6) & 1};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Timecode> VideoInfo::start_timecode() const {
  if (!timecode_text || !video) return std::nullopt;
  bool drop = timecode_text->find_first_of(";,.") != std::string::npos;
  try {
    return Timecode::parse(*timecode_text, FrameRate::of(video->frame_rate, drop));
  } catch (const Error&) {
    return std::nullopt;
  }
}

std::string VideoInfo::timecode_problem() const {
  if (start_timecode()) return {};
  if (!timecode_text)
    return "the file records no timecode: no tmcd track, no timecode tag, no DV timecode pack";
  if (!video) return "timecode " + *timecode_text + " but no video stream to give its rate";
  return "timecode '" + *timecode_text + "' does not read at the video's " +
         to_decimal_string(video->frame_rate, 3) + " fps";
}

namespace {

struct PacketCount {
  std::int64_t packets = 0;
  double end_s = 0;
};

PacketCount count_packets(const std::string& path, int stream) {
  Format format = open_format(path);
  PacketCount c;
  AVPacket* packet = av_packet_alloc();
  const AVRational base = format->streams[stream]->time_base;
  while (av_read_frame(format.get(), packet) >= 0) {
    if (packet->stream_index == stream) {
      ++c.packets;
      if (packet->pts != AV_NOPTS_VALUE)
        c.end_s = std::max(c.end_s, static_cast<double>(
                                        packet->pts + std::max<std::int64_t>(packet->duration, 0)) *
                                        av_q2d(base));
    }
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  return c;
}

}  // namespace

VideoInfo read_video_info(const std::string& path) {
  Format format = open_format(path);
  VideoInfo info;
  info.source = path;
  info.container = format->iformat->name;
  for (unsigned i = 0; i < format->nb_streams; ++i) {
    AVStream* s = format->streams[i];
    AVCodecParameters* p = s->codecpar;
    double duration = s->duration != AV_NOPTS_VALUE
                          ? static_cast<double>(s->duration) * av_q2d(s->time_base)
                          : static_cast<double>(format->duration) / AV_TIME_BASE;
    std::int64_t counted = -1;
    if (s->duration == AV_NOPTS_VALUE && format->duration == AV_NOPTS_VALUE &&
        p->codec_type == AVMEDIA_TYPE_VIDEO && !info.video) {
      // A file whose writer never finished it (a recorder killed mid-take) says no length: its
      // packets are counted, and its length runs to the last one's end.
      const PacketCount c = count_packets(path, static_cast<int>(i));
      counted = c.packets;
      duration = c.end_s;
      info.warnings.push_back("the file records no length (its writer did not finish it): " +
                              std::to_string(c.packets) + " frames counted");
    }
    if (p->codec_type == AVMEDIA_TYPE_VIDEO && !info.video) {
      VideoStreamInfo v;
      v.codec = avcodec_get_name(p->codec_id);
      v.width = p->width;
      v.height = p->height;
      AVRational rate = s->avg_frame_rate.num > 0 ? s->avg_frame_rate : s->r_frame_rate;
      if (rate.num > 0 && rate.den > 0) v.frame_rate = Rational::of(rate.num, rate.den);
      v.duration_s = duration;
      v.frames = counted >= 0 ? counted
                 : s->nb_frames > 0
                     ? s->nb_frames
                     : static_cast<std::int64_t>(std::llround(duration * av_q2d(rate)));
      info.video = v;
      if (const char* tc = tag(s->metadata, "timecode")) {
        info.timecode_text = tag_text(tc, "video stream", info.warnings);
        info.timecode_origin = "video stream tag";
      }
    } else if (p->codec_type == AVMEDIA_TYPE_AUDIO && !info.audio) {
      info.audio = VideoAudioInfo{avcodec_get_name(p->codec_id), p->sample_rate,
                                  p->ch_layout.nb_channels, duration};
    } else if (p->codec_type == AVMEDIA_TYPE_DATA && p->codec_tag == MKTAG('t', 'm', 'c', 'd')) {
      if (const char* tc = tag(s->metadata, "timecode")) {
        info.timecode_text = tag_text(tc, "tmcd track", info.warnings);
        info.timecode_origin = "tmcd track";
      }
    }
  }
  if (const char* tc = tag(format->metadata, "timecode"); tc && !info.timecode_text) {
    info.timecode_text = tag_text(tc, "container", info.warnings);
    info.timecode_origin =
        std::string(info.container) == "dv" ? "DV timecode pack" : "container tag";
  }
  if (!info.video) info.warnings.push_back("no video stream");
  return info;
}

DvTimecodes read_dv_timecodes(const std::string& path) {
  Format format = open_format(path);
  int video = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (video < 0 || format->streams[video]->codecpar->codec_id != AV_CODEC_ID_DVVIDEO) {
    throw Error(Errc::unsupported, "not DV video: only DV frames carry timecode packs",
                in_file(path), "read_video_info gives the container's timecode");
  }
  AVStream* stream = format->streams[video];
  AVRational rate = stream->avg_frame_rate.num > 0 ? stream->avg_frame_rate : stream->r_frame_rate;
  DvTimecodes result;
  AVPacket* packet = av_packet_alloc();
  while (av_read_frame(format.get(), packet) >= 0) {
    if (packet->stream_index == video) {
      std::optional<std::array<int, 5>> pack = dv_timecode_pack(packet->data, packet->size);
      if (!pack) {
        ++result.missing;
      } else {
        try {
          FrameRate fr = FrameRate::of(Rational::of(rate.num, rate.den), (*pack)[4] != 0);
          result.frames.push_back(Timecode::of((*pack)[0], (*pack)[1], (*pack)[2], (*pack)[3], fr));
        } catch (const Error&) {
          ++result.missing;  // a damaged pack
        }
      }
    }
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  return result;
}

VideoAudio read_video_audio(const std::string& path) {
  Format format = open_format(path);
  const AVCodec* codec = nullptr;
  int index = av_find_best_stream(format.get(), AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
  if (index < 0 || codec == nullptr)
    throw Error(Errc::not_found, "the video has no audio track swh can decode", in_file(path),
                "sync it by timecode alone");
  AVCodecContext* context = avcodec_alloc_context3(codec);
  std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> owned(
      context, [](AVCodecContext* c) { avcodec_free_context(&c); });
  avcodec_parameters_to_context(context, format->streams[index]->codecpar);
  int rc = avcodec_open2(context, codec, nullptr);
  if (rc < 0)
    throw Error(Errc::format_error, "cannot open the audio decoder: " + av_error(rc),
                in_file(path));
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  SwrContext* resampler = nullptr;
  rc = swr_alloc_set_opts2(&resampler, &mono, AV_SAMPLE_FMT_FLT, context->sample_rate,
                           &context->ch_layout, context->sample_fmt, context->sample_rate, 0,
                           nullptr);
  if (rc < 0 || swr_init(resampler) < 0) {
    swr_free(&resampler);
    throw Error(Errc::format_error, "cannot convert the audio track's samples", in_file(path));
  }
  VideoAudio out;
  out.sample_rate = context->sample_rate;
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto drain = [&] {
    while (avcodec_receive_frame(context, frame) >= 0) {
      std::size_t at = out.mono.size();
      out.mono.resize(at + static_cast<std::size_t>(frame->nb_samples) + 64);
      std::uint8_t* destination = reinterpret_cast<std::uint8_t*>(out.mono.data() + at);
      int converted =
          swr_convert(resampler, &destination, frame->nb_samples + 64,
                      const_cast<const std::uint8_t**>(frame->extended_data), frame->nb_samples);
      out.mono.resize(at + static_cast<std::size_t>(std::max(converted, 0)));
    }
  };
  while (av_read_frame(format.get(), packet) >= 0) {
    if (packet->stream_index == index && avcodec_send_packet(context, packet) >= 0) drain();
    av_packet_unref(packet);
  }
  avcodec_send_packet(context, nullptr);
  drain();
  av_frame_free(&frame);
  av_packet_free(&packet);
  swr_free(&resampler);
  return out;
}

VideoFrameReader::VideoFrameReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(Errc::not_found, "no such file", in_file(path), "check the path");
  if (!capture_.open(path, cv::CAP_FFMPEG))
    throw Error(Errc::format_error, "OpenCV cannot open the video", in_file(path),
                "check that FFmpeg reads it");
}

bool VideoFrameReader::next(cv::Mat& frame, double& time_s) {
  if (!capture_.read(frame) || frame.empty()) return false;
  time_s = capture_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
  ++index_;
  return true;
}

}  // namespace swh::formats
