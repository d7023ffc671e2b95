// Reading an instant in one unit and restating it in all the others.
#include "core/time_conversion.hpp"

#include <charconv>
#include <string>

#include "core/media_time.hpp"
#include "swh/error.hpp"

namespace swh {
namespace {

std::int64_t parse_count(std::string_view text, const char* unit) {
  std::int64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    throw Error(Errc::parse_error, "'" + std::string(text) + "' is not a whole number of " + unit,
                {}, "write a whole number such as 107892, or choose another unit with --from");
  }
  return value;
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

}  // namespace

TimeUnit guess_time_unit(std::string_view text) {
  if (text.find_first_of(":;") != std::string_view::npos) return TimeUnit::timecode;
  if (text.find('.') != std::string_view::npos || (!text.empty() && text.back() == 's')) {
    return TimeUnit::seconds;
  }
  return TimeUnit::frames;
}

TimeUnit parse_time_unit(std::string_view name) {
  if (name == "timecode") return TimeUnit::timecode;
  if (name == "frames") return TimeUnit::frames;
  if (name == "seconds") return TimeUnit::seconds;
  if (name == "samples") return TimeUnit::samples;
  throw Error(Errc::parse_error, "'" + std::string(name) + "' is not a unit of time", {},
              "use timecode, frames, seconds or samples");
}

TimeInUnits convert_time(std::string_view text, TimeUnit unit, const FrameRate& rate,
                         std::int64_t sample_rate) {
  TimeInUnits out;
  switch (unit) {
    case TimeUnit::timecode:
    case TimeUnit::frames:
      out.frames = unit == TimeUnit::timecode ? Timecode::parse(text, rate).frame_count()
                                              : parse_count(text, "frames");
      out.seconds = frame_start_seconds(out.frames, rate);
      out.samples = first_sample_of_frame(out.frames, rate, sample_rate);
      break;
    case TimeUnit::seconds: {
      std::string_view number = text;
      if (!number.empty() && number.back() == 's') number.remove_suffix(1);
      try {
        out.seconds = Rational::parse(number);
      } catch (const Error&) {
        throw Error(Errc::parse_error, "'" + std::string(text) + "' is not a number of seconds", {},
                    "write seconds as 12.5 or 12.5s");
      }
      out.frames = frame_at_seconds(out.seconds, rate);
      out.samples = sample_at_seconds(out.seconds, sample_rate);
      break;
    }
    case TimeUnit::samples:
      out.samples = parse_count(text, "samples");
      out.seconds = sample_start_seconds(out.samples, sample_rate);
      out.frames = frame_containing_sample(out.samples, rate, sample_rate);
      break;
  }
  out.timecode = Timecode::from_frame_count(out.frames, rate);
  out.day = floor_div(out.frames, frames_per_day(rate));
  return out;
}

}  // namespace swh
