// Timecode parsing, formatting and drop-frame arithmetic.
#include "core/timecode.hpp"

#include <cstdio>

#include "swh/error.hpp"

namespace swh {
namespace {

constexpr std::string_view kFormatHint = "write HH:MM:SS:FF, or HH:MM:SS;FF for drop-frame";

std::int64_t frames_per_ten_minutes(const FrameRate& rate) {
  return 600LL * rate.nominal() - 9LL * rate.dropped_per_minute();
}

enum class Field { hours, minutes, seconds, frames };

struct LabelProblem {
  Field field;
  std::string message;  // empty when the label exists
  std::string hint;
};

std::string two_digits(int value) {
  return (value < 10 ? "0" : "") + std::to_string(value);
}

// Why the label does not exist at the rate; an empty message if it does.
LabelProblem label_problem(int hours, int minutes, int seconds, int frames, const FrameRate& rate) {
  int nominal = rate.nominal();
  if (hours < 0 || hours > 23) return {Field::hours, "hours run 00–23", {}};
  if (minutes < 0 || minutes > 59) return {Field::minutes, "minutes run 00–59", {}};
  if (seconds < 0 || seconds > 59) return {Field::seconds, "seconds run 00–59", {}};
  if (frames < 0 || frames >= nominal) {
    return {Field::frames, "frames run 00–" + two_digits(nominal - 1),
            "check the frame rate of the source"};
  }
  int dropped = rate.dropped_per_minute();
  if (dropped > 0 && seconds == 0 && minutes % 10 != 0 && frames < dropped) {
    return {Field::frames,
            "drop-frame timecode skips frames 00–" + two_digits(dropped - 1) +
                " at the start of every minute except minutes 00, 10, 20, 30, 40 and 50",
            "the label after " + two_digits(hours) + ":" + two_digits(minutes - 1) + ":59;" +
                two_digits(nominal - 1) + " is " + two_digits(hours) + ":" + two_digits(minutes) +
                ":00;" + two_digits(dropped)};
  }
  return {};
}

// Reads `digits` decimal digits at text[pos]; -1 if they are not all digits.
int read_field(std::string_view text, std::size_t pos, std::size_t digits) {
  if (pos + digits > text.size()) return -1;
  int value = 0;
  for (std::size_t i = 0; i < digits; ++i) {
    char c = text[pos + i];
    if (c < '0' || c > '9') return -1;
    value = value * 10 + (c - '0');
  }
  return value;
}

bool is_drop_separator(char c) {
  return c == ';' || c == ',' || c == '.';
}

}  // namespace

std::int64_t frames_per_day(const FrameRate& rate) {
  return 144 * frames_per_ten_minutes(rate);
}

Timecode Timecode::of(int hours, int minutes, int seconds, int frames, const FrameRate& rate) {
  LabelProblem problem = label_problem(hours, minutes, seconds, frames, rate);
  if (!problem.message.empty()) {
    throw Error(Errc::invalid_argument,
                two_digits(hours) + ":" + two_digits(minutes) + ":" + two_digits(seconds) +
                    (rate.drop_frame ? ";" : ":") + two_digits(frames) + " does not exist at " +
                    rate.name() + ": " + problem.message,
                {}, problem.hint);
  }
  return Timecode{hours, minutes, seconds, frames, rate};
}

Timecode Timecode::parse(std::string_view text, const FrameRate& rate) {
  std::string quoted = "'" + std::string(text) + "'";
  auto fail = [&](std::size_t column, const std::string& why) {
    ErrorPosition where;
    where.column = static_cast<int>(column + 1);
    return Error(Errc::parse_error, quoted + " is not a timecode at " + rate.name() + ": " + why,
                 where, std::string(kFormatHint));
  };
  // Hours may have one digit ("1:00:00:00"); everything after is fixed-width.
  std::size_t hour_digits = text.size() > 1 && text[1] == ':' ? 1 : 2;
  int hours = read_field(text, 0, hour_digits);
  if (hours < 0) throw fail(0, "it must start with the hours");
  std::size_t pos = hour_digits;
  auto expect_colon = [&](const char* after) {
    if (pos >= text.size() || text[pos] != ':') {
      throw fail(pos, std::string("expected ':' after the ") + after);
    }
    ++pos;
  };
  expect_colon("hours");
  int minutes = read_field(text, pos, 2);
  if (minutes < 0) throw fail(pos, "expected two digits of minutes");
  pos += 2;
  expect_colon("minutes");
  int seconds = read_field(text, pos, 2);
  if (seconds < 0) throw fail(pos, "expected two digits of seconds");
  pos += 2;
  if (pos >= text.size() || (text[pos] != ':' && !is_drop_separator(text[pos]))) {
    throw fail(pos, "expected ':' or ';' before the frames");
  }
  char separator = text[pos];
  if (is_drop_separator(separator) && !rate.drop_frame) {
    throw fail(pos, std::string("'") + separator + "' marks drop-frame timecode, but " +
                        rate.name() +
                        " is not a drop-frame rate; use ':' or a rate such as "
                        "29.97df");
  }
  ++pos;
  std::size_t frame_digits = rate.nominal() > 100 ? 3 : 2;
  int frames = read_field(text, pos, frame_digits);
  if (frames < 0 || text.size() != pos + frame_digits) {
    throw fail(pos, "expected " + std::to_string(frame_digits) + " digits of frames at the end");
  }
  LabelProblem problem = label_problem(hours, minutes, seconds, frames, rate);
  if (!problem.message.empty()) {
    std::size_t field_start[] = {0, hour_digits + 1, hour_digits + 4, hour_digits + 7};
    ErrorPosition where;
    where.column = static_cast<int>(field_start[static_cast<int>(problem.field)] + 1);
    throw Error(Errc::parse_error,
                quoted + " does not exist at " + rate.name() + ": " + problem.message, where,
                problem.hint);
  }
  return Timecode{hours, minutes, seconds, frames, rate};
}

Timecode Timecode::from_frame_count(std::int64_t frame_count, const FrameRate& rate) {
  std::int64_t day = frames_per_day(rate);
  std::int64_t n = ((frame_count % day) + day) % day;
  std::int64_t dropped = rate.dropped_per_minute();
  if (dropped > 0) {
    // Put back the labels skipped so far, then count as if no label were dropped.
    std::int64_t per_ten = frames_per_ten_minutes(rate);
    std::int64_t per_minute = 60LL * rate.nominal() - dropped;
    std::int64_t tens = n / per_ten;
    std::int64_t within = n % per_ten;
    std::int64_t skipped_minutes = within < dropped ? 0 : (within - dropped) / per_minute;
    n += 9 * dropped * tens + dropped * skipped_minutes;
  }
  std::int64_t nominal = rate.nominal();
  Timecode tc;
  tc.rate = rate;
  tc.frames = static_cast<int>(n % nominal);
  std::int64_t total_seconds = n / nominal;
  tc.seconds = static_cast<int>(total_seconds % 60);
  tc.minutes = static_cast<int>((total_seconds / 60) % 60);
  tc.hours = static_cast<int>(total_seconds / 3600);
  return tc;
}

std::int64_t Timecode::frame_count() const {
  std::int64_t nominal = rate.nominal();
  std::int64_t total_minutes = 60LL * hours + minutes;
  std::int64_t labels = (3600LL * hours + 60LL * minutes + seconds) * nominal + frames;
  return labels - rate.dropped_per_minute() * (total_minutes - total_minutes / 10);
}

std::string Timecode::to_string() const {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%02d:%02d:%02d%c%0*d", hours, minutes, seconds,
                rate.drop_frame ? ';' : ':', rate.nominal() > 100 ? 3 : 2, frames);
  return buffer;
}

Timecode add_frames(const Timecode& tc, std::int64_t delta) {
  return Timecode::from_frame_count(tc.frame_count() + delta % frames_per_day(tc.rate), tc.rate);
}

std::int64_t frames_forward(const Timecode& from, const Timecode& to) {
  if (!(from.rate == to.rate)) {
    throw Error(Errc::invalid_argument, "timecodes " + from.to_string() + " at " +
                                            from.rate.name() + " and " + to.to_string() + " at " +
                                            to.rate.name() + " have different rates");
  }
  std::int64_t day = frames_per_day(from.rate);
  return ((to.frame_count() - from.frame_count()) % day + day) % day;
}

}  // namespace swh
