#include "capture/frame_sidecar.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

#include "swh/error.hpp"

namespace swh::capture {
namespace {

constexpr std::string_view kMagic = "# swh camera frames 1";
constexpr std::string_view kColumns = "frame,device_ns,host_ns,time_of_day_s,timecode,flags";

template <typename Number>
bool read_number(std::string_view text, Number& out) {
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, out);
  return error == std::errc() && at == end;
}

// The fields of one line, split at commas (no field holds one).
std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos;
       start = comma + 1)
    fields.push_back(line.substr(start, comma - start));
  fields.push_back(line.substr(start));
  return fields;
}

}  // namespace

std::vector<ClockSample> FrameSidecar::clock_samples() const {
  std::vector<ClockSample> samples;
  samples.reserve(frames.size());
  for (const FrameRecord& f : frames) {
    if (f.incomplete || (clock == ClockSource::camera && !f.device_ns)) continue;
    samples.push_back({f.frame_id, f.device_ns, f.host_ns});
  }
  return samples;
}

CameraClockFit FrameSidecar::fit_clock(const std::string& source) const {
  CameraClock fitted(clock, nominal_fps);
  for (const ClockSample& sample : clock_samples()) fitted.add(sample);
  if (fitted.size() == 0) {
    throw Error(Errc::parse_error, "the frames file has no whole frame to fit the clock to",
                ErrorPosition::of(source), "the video is placed by its timecode instead");
  }
  return fitted.fit();
}

std::uint64_t FrameSidecar::frames_lost() const {
  std::uint64_t lost = 0;
  for (const FrameRecord& f : frames) lost += f.lost_before;
  return lost;
}

std::string sidecar_header(const FrameSidecar& sidecar) {
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", sidecar.nominal_fps);
  return std::string(kMagic) + "\n# camera " + sidecar.camera + "; clock " +
         std::string(kClockSourceNames[sidecar.clock]) + "; nominal_fps " + fps +
         "; session_rate " + sidecar.session_rate.name() + "; utc_offset_s " +
         std::to_string(sidecar.utc_offset_s) + "\n" + std::string(kColumns) + "\n";
}

std::string sidecar_line(const FrameRecord& f) {
  char time[32];
  std::snprintf(time, sizeof time, "%.6f", f.time_of_day_s);
  std::string flags;
  if (f.lost_before) flags = "lost " + std::to_string(f.lost_before);
  if (f.incomplete) flags += std::string(flags.empty() ? "" : " ") + "incomplete";
  return std::to_string(f.frame_id) + "," + (f.device_ns ? std::to_string(*f.device_ns) : "") +
         "," + std::to_string(f.host_ns) + "," + time + "," + f.timecode + "," + flags + "\n";
}

SidecarRead parse_sidecar(std::string_view text, const std::string& source) {
  SidecarRead read;
  FrameSidecar& s = read.sidecar;
  std::size_t line_number = 0, start = 0;
  auto fail = [&](std::size_t column, const std::string& what) {
    ErrorPosition at = ErrorPosition::of(source);
    at.line = static_cast<int>(line_number);
    at.column = static_cast<int>(column);
    throw Error(Errc::parse_error, what, at,
                "give the .frames.csv swh-captured wrote beside the video");
  };
  bool header_done = false;
  while (start < text.size()) {
    ++line_number;
    const std::size_t newline = text.find('\n', start);
    if (newline == std::string_view::npos) {
      // A recorder killed mid-line leaves it unterminated: the frames before it stand.
      if (header_done && line_number > 3)
        read.cut_short = true;
      else
        fail(1, "the file ends inside its header");
      break;
    }
    const std::string_view line = text.substr(start, newline - start);
    start = newline + 1;
    if (line_number == 1) {
      if (line != kMagic)
        fail(1, "not an swh camera frames file (its first line is not \"" + std::string(kMagic) +
                    "\")");
      continue;
    }
    if (line_number == 2) {
      // "# camera NAME; clock CLOCK; nominal_fps F; session_rate R"
      if (!line.starts_with("# ")) fail(1, "expected the camera's description");
      std::string_view rest = line.substr(2);
      bool have_rate = false, have_clock = false;
      while (!rest.empty()) {
        const std::size_t semicolon = rest.find("; ");
        const std::string_view item = rest.substr(0, semicolon);
        rest =
            semicolon == std::string_view::npos ? std::string_view() : rest.substr(semicolon + 2);
        const std::size_t space = item.find(' ');
        const std::string_view key = item.substr(0, space);
        const std::string_view value =
            space == std::string_view::npos ? std::string_view() : item.substr(space + 1);
        const std::size_t column = static_cast<std::size_t>(item.data() - line.data()) + 1;
        if (key == "camera") {
          s.camera = std::string(value);
        } else if (key == "clock") {
          const std::optional<ClockSource> clock = kClockSourceNames.find(value);
          if (!clock) fail(column, "no clock \"" + std::string(value) + "\"");
          s.clock = *clock;
          have_clock = true;
        } else if (key == "nominal_fps") {
          if (!read_number(value, s.nominal_fps) || !(s.nominal_fps > 0 && s.nominal_fps < 10000))
            fail(column, "the nominal rate \"" + std::string(value) + "\" is not a frame rate");
          have_rate = true;
        } else if (key == "utc_offset_s") {
          if (!read_number(value, s.utc_offset_s) || std::abs(s.utc_offset_s) > 14 * 3600)
            fail(column, "the time zone \"" + std::string(value) + "\" is not seconds from UTC");
        } else if (key == "session_rate") {
          try {
            s.session_rate = FrameRate::parse(value);
          } catch (const Error& e) {
            fail(column, "the session rate: " + e.message());
          }
        }
      }
      if (!have_rate || !have_clock) fail(1, "the description lacks the clock or nominal_fps");
      continue;
    }
    if (line_number == 3) {
      if (line != kColumns) fail(1, "expected the columns " + std::string(kColumns));
      header_done = true;
      continue;
    }
    const std::vector<std::string_view> f = fields_of(line);
    if (f.size() != 6) fail(1, "a frame has 6 fields, this line " + std::to_string(f.size()));
    FrameRecord r;
    const auto column_of = [&](std::size_t i) {
      return static_cast<std::size_t>(f[i].data() - line.data()) + 1;
    };
    if (!read_number(f[0], r.frame_id)) fail(column_of(0), "the frame id is not a count");
    if (!f[1].empty()) {
      std::int64_t device = 0;
      if (!read_number(f[1], device)) fail(column_of(1), "the camera time is not a number");
      r.device_ns = device;
    }
    if (!read_number(f[2], r.host_ns)) fail(column_of(2), "the host time is not a number");
    if (!read_number(f[3], r.time_of_day_s) || !(r.time_of_day_s >= 0 && r.time_of_day_s < 86400))
      fail(column_of(3), "the time of day is not seconds since midnight");
    r.timecode = std::string(f[4]);
    std::string_view flags = f[5];
    while (!flags.empty()) {
      const std::size_t space = flags.find(' ');
      const std::string_view word = flags.substr(0, space);
      flags = space == std::string_view::npos ? std::string_view() : flags.substr(space + 1);
      if (word == "incomplete") {
        r.incomplete = true;
      } else if (word == "lost") {
        const std::size_t next = flags.find(' ');
        if (!read_number(flags.substr(0, next), r.lost_before))
          fail(column_of(5), "\"lost\" is followed by a count");
        flags = next == std::string_view::npos ? std::string_view() : flags.substr(next + 1);
      } else {
        fail(column_of(5), "no flag \"" + std::string(word) + "\"");
      }
    }
    if (!s.frames.empty() && r.frame_id <= s.frames.back().frame_id)
      fail(column_of(0), "frame " + std::to_string(r.frame_id) + " comes after frame " +
                             std::to_string(s.frames.back().frame_id));
    s.frames.push_back(std::move(r));
  }
  if (!header_done) fail(1, "the file ends inside its header");
  return read;
}

}  // namespace swh::capture
