// LTC through libltc: decoding with rate detection and stream events, and encoding.
#include "formats/ltc.hpp"

#include <ltc.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/media_time.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

constexpr int kQueue = 64;

std::string seconds_text(std::int64_t samples, int rate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", static_cast<double>(samples) / rate);
  return buffer;
}

// The LTC rate whose frame length best matches the measured one. The drop-frame bit chooses
// between 29.97 DF and the rest; 29.97 and 30 (and 23.976 and 24) differ by 0.1%, which the
// average over many frames resolves.
FrameRate detect_rate(double measured_fps, bool drop_frame_bit, int highest_label) {
  if (drop_frame_bit) return rates::fps29_97_df;
  const FrameRate candidates[] = {rates::fps23_976, rates::fps24, rates::fps25, rates::fps29_97_ndf,
                                  rates::fps30};
  FrameRate best = rates::fps25;
  double best_error = 1e9;
  for (const FrameRate& c : candidates) {
    if (highest_label >= c.nominal()) continue;  // a label the rate cannot have
    double error = std::fabs(measured_fps - c.fps.to_double()) / c.fps.to_double();
    if (error < best_error) {
      best_error = error;
      best = c;
    }
  }
  if (best_error > 0.05) {
    throw Error(Errc::format_error,
                "LTC frames arrive at " + std::to_string(measured_fps) +
                    " per second, which is no LTC rate (24, 23.976, 25, 29.97, 30)",
                {}, "check the sample rate of the audio, or give the frame rate");
  }
  return best;
}

}  // namespace

double LtcTrack::samples_per_frame() const {
  return sample_rate / rate.fps.to_double();
}

std::optional<double> LtcTrack::frame_at_sample(std::int64_t sample) const {
  if (frames.empty()) return std::nullopt;
  auto after =
      std::lower_bound(frames.begin(), frames.end(), sample,
                       [](const LtcFrame& f, std::int64_t s) { return f.first_sample < s; });
  const LtcFrame* nearest = &frames.front();
  if (after == frames.end()) {
    nearest = &frames.back();
  } else if (after != frames.begin()) {
    const LtcFrame& before = *(after - 1);
    nearest = (sample - before.first_sample) <= (after->first_sample - sample) ? &before : &*after;
  } else {
    nearest = &*after;
  }
  double direction = nearest->reverse ? -1.0 : 1.0;
  return static_cast<double>(nearest->timecode.frame_count()) +
         direction * static_cast<double>(sample - nearest->first_sample) / samples_per_frame();
}

std::optional<Timecode> LtcTrack::timecode_at_sample(std::int64_t sample) const {
  std::optional<double> frame = frame_at_sample(sample);
  if (!frame) return std::nullopt;
  return Timecode::from_frame_count(static_cast<std::int64_t>(std::floor(*frame + 1e-6)), rate);
}

LtcDecoder::LtcDecoder(int sample_rate, std::optional<FrameRate> rate)
    : sample_rate_(sample_rate), rate_(rate) {
  if (sample_rate <= 0)
    throw Error(Errc::invalid_argument, "sample rate " + std::to_string(sample_rate) + " Hz", {},
                "give the audio's sample rate");
  // libltc wants audio samples per video frame as a first guess; it follows the signal after.
  double fps = rate ? rate->fps.to_double() : 25.0;
  decoder_ = ltc_decoder_create(static_cast<int>(std::lround(sample_rate / fps)), kQueue);
  if (decoder_ == nullptr) throw Error(Errc::io_error, "libltc could not create a decoder");
}

LtcDecoder::~LtcDecoder() {
  ltc_decoder_free(decoder_);
}

void LtcDecoder::drain() {
  LTCFrameExt frame;
  while (ltc_decoder_read(decoder_, &frame) > 0) {
    SMPTETimecode tc;
    ltc_frame_to_time(&tc, &frame.ltc, 0);
    raw_.push_back({tc.hours, tc.mins, tc.secs, tc.frame, frame.ltc.dfbit != 0, frame.off_start,
                    frame.off_end, frame.reverse != 0,
                    static_cast<std::uint32_t>(ltc_frame_get_user_bits(&frame.ltc))});
  }
}

template <typename Sample, typename Write>
void LtcDecoder::feed(std::span<const Sample> samples, Write write_block) {
  // libltc takes a mutable buffer but does not change it; blocks are copied to keep that promise.
  std::vector<Sample> block;
  for (std::size_t begin = 0; begin < samples.size(); begin += 4096) {
    std::size_t count = std::min<std::size_t>(4096, samples.size() - begin);
    block.assign(samples.begin() + static_cast<std::ptrdiff_t>(begin),
                 samples.begin() + static_cast<std::ptrdiff_t>(begin + count));
    write_block(block.data(), count, position_);
    position_ += static_cast<std::int64_t>(count);
    drain();
  }
}

void LtcDecoder::write(std::span<const float> samples) {
  feed(samples, [this](float* data, std::size_t count, std::int64_t at) {
    ltc_decoder_write_float(decoder_, data, count, at);
  });
}

void LtcDecoder::write_unsigned8(std::span<const std::uint8_t> samples) {
  feed(samples, [this](std::uint8_t* data, std::size_t count, std::int64_t at) {
    ltc_decoder_write(decoder_, data, count, at);
  });
}

LtcTrack LtcDecoder::finish() {
  drain();
  LtcTrack track;
  track.sample_rate = sample_rate_;
  if (raw_.empty()) {
    track.rate = rate_.value_or(rates::fps25);
    return track;
  }
  if (rate_) {
    track.rate = *rate_;
  } else {
    // Average frame length over the whole run, from the first to the last frame start.
    std::int64_t span = raw_.back().first - raw_.front().first;
    double measured =
        raw_.size() > 1 && span > 0
            ? sample_rate_ * static_cast<double>(raw_.size() - 1) / static_cast<double>(span)
            : sample_rate_ / static_cast<double>(raw_.front().last - raw_.front().first + 1);
    int highest = 0;
    bool drop = false;
    for (const Raw& r : raw_) {
      highest = std::max(highest, r.frames);
      drop = drop || r.drop_frame;
    }
    // Drop-outs inflate the span; the median frame length is steadier when there are gaps.
    std::vector<std::int64_t> lengths;
    for (const Raw& r : raw_) lengths.push_back(r.last - r.first + 1);
    std::nth_element(lengths.begin(),
                     lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2),
                     lengths.end());
    double median_fps = sample_rate_ / static_cast<double>(lengths[lengths.size() / 2]);
    if (std::fabs(measured - median_fps) / median_fps > 0.01) measured = median_fps;
    track.rate = detect_rate(measured, drop, highest);
    track.rate_detected = true;
  }
  const double spf = track.samples_per_frame();
  for (const Raw& r : raw_) {
    // libltc ends a frame at the next transition it hears, so the frame before a silence seems
    // to last through it; its bits end one frame length after they begin.
    std::int64_t last = r.last;
    if (static_cast<double>(last - r.first + 1) > 1.5 * spf) last = r.first + std::llround(spf) - 1;
    try {
      track.frames.push_back({Timecode::of(r.hours, r.minutes, r.seconds, r.frames, track.rate),
                              r.first, last, r.reverse, r.user_bits});
    } catch (const Error& e) {
      track.events.push_back({LtcEvent::Kind::bad_label, r.first,
                              "at " + seconds_text(r.first, sample_rate_) + ": " + e.message()});
    }
  }
  for (std::size_t i = 1; i < track.frames.size(); ++i) {
    const LtcFrame& a = track.frames[i - 1];
    const LtcFrame& b = track.frames[i];
    std::int64_t gap = b.first_sample - a.first_sample;
    if (a.reverse != b.reverse) {
      track.events.push_back({LtcEvent::Kind::reverse, b.first_sample,
                              "at " + seconds_text(b.first_sample, sample_rate_) +
                                  " the timecode runs " +
                                  (b.reverse ? "backwards" : "forwards again")});
    }
    std::int64_t elapsed_frames = std::llround(static_cast<double>(gap) / spf);
    if (static_cast<double>(gap) > 1.5 * spf) {
      track.events.push_back({LtcEvent::Kind::dropout, a.last_sample + 1,
                              "no LTC from " + seconds_text(a.last_sample + 1, sample_rate_) +
                                  " to " + seconds_text(b.first_sample, sample_rate_)});
    }
    std::int64_t expected =
        a.timecode.frame_count() + (b.reverse ? -elapsed_frames : elapsed_frames);
    std::int64_t day = frames_per_day(track.rate);
    if (((b.timecode.frame_count() - expected) % day + day) % day != 0) {
      track.events.push_back({LtcEvent::Kind::jump, b.first_sample,
                              "at " + seconds_text(b.first_sample, sample_rate_) +
                                  " the timecode jumps from " + a.timecode.to_string() + " to " +
                                  b.timecode.to_string()});
    }
  }
  return track;
}

LtcTrack decode_ltc(std::span<const float> samples, int sample_rate,
                    std::optional<FrameRate> rate) {
  LtcDecoder decoder(sample_rate, rate);
  decoder.write(samples);
  return decoder.finish();
}

std::optional<LtcChannel> find_ltc_channel(std::span<const float> interleaved, int channels,
                                           int sample_rate) {
  if (channels <= 0 || sample_rate <= 0) return std::nullopt;
  const std::size_t stride = static_cast<std::size_t>(channels);
  std::vector<float> channel;
  for (int c = 0; c < channels; ++c) {
    channel.clear();
    for (std::size_t i = static_cast<std::size_t>(c); i < interleaved.size(); i += stride)
      channel.push_back(interleaved[i]);
    LtcTrack track;
    try {
      track = decode_ltc(channel, sample_rate);
    } catch (const Error&) {
      continue;  // something LTC-like at no LTC rate: not timecode
    }
    if (track.frames.size() >= 5) return LtcChannel{c, std::move(track)};
  }
  return std::nullopt;
}

std::vector<float> encode_ltc(const Timecode& start, std::int64_t frame_count, int sample_rate,
                              float amplitude) {
  int nominal = start.rate.nominal();
  if (nominal != 24 && nominal != 25 && nominal != 30) {
    throw Error(Errc::invalid_argument,
                "LTC runs at 24, 25 or 30 frames per second (and 23.976 or 29.97), not " +
                    start.rate.name());
  }
  LTC_TV_STANDARD standard = nominal == 25   ? LTC_TV_625_50
                             : nominal == 24 ? LTC_TV_FILM_24
                                             : LTC_TV_525_60;
  LTCEncoder* encoder =
      ltc_encoder_create(sample_rate, start.rate.fps.to_double(), standard, LTC_BGF_DONT_TOUCH);
  if (encoder == nullptr)
    throw Error(Errc::invalid_argument,
                "libltc cannot encode at " + std::to_string(sample_rate) + " Hz");
  SMPTETimecode tc;
  std::memset(&tc, 0, sizeof tc);
  std::strcpy(tc.timezone, "+0000");
  tc.hours = static_cast<unsigned char>(start.hours);
  tc.mins = static_cast<unsigned char>(start.minutes);
  tc.secs = static_cast<unsigned char>(start.seconds);
  tc.frame = static_cast<unsigned char>(start.frames);
  ltc_encoder_set_timecode(encoder, &tc);
  LTCFrame frame;
  ltc_encoder_get_frame(encoder, &frame);
  frame.dfbit = start.rate.drop_frame ? 1 : 0;
  ltc_encoder_set_frame(encoder, &frame);
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(static_cast<double>(frame_count) * sample_rate /
                                       start.rate.fps.to_double()) +
              16);
  for (std::int64_t i = 0; i < frame_count; ++i) {
    ltc_encoder_encode_frame(encoder);
    ltcsnd_sample_t* buffer = nullptr;
    int size = ltc_encoder_get_bufferptr(encoder, &buffer, 1);
    for (int s = 0; s < size; ++s)
      out.push_back(amplitude * (static_cast<float>(buffer[s]) - 128.0f) / 127.0f);
    ltc_encoder_inc_timecode(encoder);
  }
  ltc_encoder_free(encoder);
  return out;
}

}  // namespace swh::formats
