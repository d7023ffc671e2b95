// Frame-rate validation, naming and parsing.
#include "core/frame_rate.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "core/text.hpp"
#include "swh/error.hpp"

namespace swh {
namespace {

constexpr std::string_view kRateHint =
    "write 23.976, 24, 25, 29.97df, 29.97ndf, 30, 50, 59.94df, 59.94ndf or 60 "
    "(or an exact ratio such as 30000/1001df)";

bool is_ntsc(const Rational& fps) {
  return fps.den == 1001 && fps.num % 1000 == 0;
}

// Splits "29.97df" / "29.97 DF" / "30000/1001-drop" into number and drop-frame suffix.
struct RateText {
  std::string number;
  std::string suffix;
};

RateText split_rate_text(std::string_view text) {
  std::string lower = ascii_lowercase(text);
  std::size_t end = lower.find_first_not_of("0123456789./");
  RateText parts{lower.substr(0, end), end == std::string::npos ? "" : lower.substr(end)};
  parts.suffix.erase(std::remove_if(parts.suffix.begin(), parts.suffix.end(),
                                    [](char c) { return c == ' ' || c == '-' || c == '_'; }),
                     parts.suffix.end());
  return parts;
}

// Decimal shorthands of the NTSC family map to their exact N×1000/1001 rate: 23.976 and
// 23.98 are 24000/1001, 29.97 is 30000/1001, 59.94 is 60000/1001.
Rational exact_rate(const std::string& number) {
  Rational value = Rational::parse(number);
  if (number.find('.') == std::string::npos) return value;
  double decimal = value.to_double();
  double nominal = std::round(decimal);
  bool whole = std::abs(decimal - nominal) < 0.006;
  bool near_ntsc = std::abs(decimal - nominal * 1000.0 / 1001.0) < 0.006;
  if (nominal >= 1 && !whole && near_ntsc) {
    return Rational::of(static_cast<std::int64_t>(nominal) * 1000, 1001);
  }
  return value;
}

}  // namespace

int FrameRate::nominal() const {
  return static_cast<int>(round(fps));
}

int FrameRate::dropped_per_minute() const {
  return drop_frame ? nominal() / 15 : 0;
}

std::string FrameRate::name() const {
  struct Named {
    const FrameRate* rate;
    const char* name;
  };
  const Named named[] = {
      {&rates::fps23_976, "23.976"},
      {&rates::fps24, "24"},
      {&rates::fps25, "25"},
      {&rates::fps29_97_df, "29.97df"},
      {&rates::fps29_97_ndf, "29.97ndf"},
      {&rates::fps30, "30"},
      {&rates::fps50, "50"},
      {&rates::fps59_94_df, "59.94df"},
      {&rates::fps59_94_ndf, "59.94ndf"},
      {&rates::fps60, "60"},
  };
  for (const Named& entry : named) {
    if (*entry.rate == *this) return entry.name;
  }
  return fps.to_string() + (drop_frame ? "df" : "");
}

FrameRate FrameRate::of(Rational fps, bool drop_frame) {
  bool whole = fps.den == 1 && fps.num >= 1 && fps.num <= 1000;
  bool ntsc = is_ntsc(fps) && fps.num >= 1000 && fps.num <= 1000 * 1000;
  if (!whole && !ntsc) {
    throw Error(Errc::invalid_argument,
                "no SMPTE timecode exists at " + to_decimal_string(fps, 6) +
                    " fps: timecode needs a whole number of frames per second from 1 to 1000, "
                    "or an NTSC rate N×1000/1001",
                {}, std::string(kRateHint));
  }
  if (drop_frame && !(ntsc && (fps.num == 30000 || fps.num == 60000))) {
    throw Error(Errc::invalid_argument,
                "drop-frame timecode exists only at 29.97 and 59.94 fps, not at " +
                    to_decimal_string(fps, 6),
                {}, "drop the 'df' suffix, or use 29.97df or 59.94df");
  }
  return FrameRate{fps, drop_frame};
}

FrameRate FrameRate::parse(std::string_view text) {
  RateText parts = split_rate_text(text);
  auto refuse = [&](const std::string& why) {
    return Error(Errc::parse_error, "'" + std::string(text) + "' is not a frame rate: " + why, {},
                 std::string(kRateHint));
  };
  if (parts.number.empty()) throw refuse("it does not start with a number");
  const std::string& suffix = parts.suffix;
  std::optional<bool> given;  // drop-frame as the text says, if it says
  if (suffix == "df" || suffix == "drop" || suffix == "dropframe") {
    given = true;
  } else if (suffix == "ndf" || suffix == "nd" || suffix == "nondrop" || suffix == "nondropframe") {
    given = false;
  } else if (!suffix.empty() && suffix != "fps") {
    throw refuse("unknown suffix '" + suffix + "' (expected df or ndf)");
  }
  Rational fps;
  try {
    fps = exact_rate(parts.number);
  } catch (const Error&) {
    throw refuse("'" + parts.number + "' is not a number");
  }
  if (!given && is_ntsc(fps) && (fps.num == 30000 || fps.num == 60000)) {
    throw Error(
        Errc::parse_error,
        "'" + std::string(text) + "' is ambiguous: at " + to_decimal_string(fps, 2) +
            " fps timecode may be drop-frame or not, and every label differs",
        {}, "write " + to_decimal_string(fps, 2) + "df or " + to_decimal_string(fps, 2) + "ndf");
  }
  return of(fps, given.value_or(false));
}

}  // namespace swh
