// One instant written in any of swh's time units, read and restated in all of them: what
// `swh timecode` prints, and what operators type when they line up streams by hand.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/frame_rate.hpp"
#include "core/rational.hpp"
#include "core/timecode.hpp"

namespace swh {

enum class TimeUnit { timecode, frames, seconds, samples };

// "01:00:00;00" is a timecode, "12.5" or "12.5s" seconds, "107892" a frame count. Samples are
// never guessed (they look like frame counts) and must be asked for.
TimeUnit guess_time_unit(std::string_view text);

// Throws swh::Error (parse_error) naming the unit, if the text is not one.
TimeUnit parse_time_unit(std::string_view name);

struct TimeInUnits {
  std::int64_t frames = 0;   // frame count since 00:00:00:00 of day 0; may exceed one day
  Timecode timecode;         // the label of that frame within its day
  std::int64_t day = 0;      // how many midnights after day 0 (negative: before)
  Rational seconds;          // the instant itself: frame or sample start, or as given
  std::int64_t samples = 0;  // the sample at `sample_rate` during which the instant falls,
                             // or the first sample of the frame
};

// Reads `text` in `unit`. A frame or a timecode stands for the instant its frame starts; seconds
// and samples are placed in the frame that contains them.
TimeInUnits convert_time(std::string_view text, TimeUnit unit, const FrameRate& rate,
                         std::int64_t sample_rate);

}  // namespace swh
