// SMPTE timecode labels (HH:MM:SS:FF) and their exact frame arithmetic, drop-frame included.
//
// A Timecode is a label of one frame within a day at its rate. frame_count() is the number of
// frames since 00:00:00:00; from_frame_count() is its inverse and wraps at midnight, so adding
// frames to 23:59:59;29 gives 00:00:00;00. Drop-frame labels that do not exist (00:01:00;00 at
// 29.97df) are refused by parse() and never produced.
//
//   Timecode tc = Timecode::parse("01:00:00;00", rates::fps29_97_df);
//   tc.frame_count();                                            // 107892
//   Timecode::from_frame_count(107892, rates::fps29_97_df).to_string();  // "01:00:00;00"
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/frame_rate.hpp"

namespace swh {

struct Timecode {
  int hours = 0;    // 0–23
  int minutes = 0;  // 0–59
  int seconds = 0;  // 0–59
  int frames = 0;   // 0 to rate.nominal() - 1
  FrameRate rate;

  // Parses "HH:MM:SS:FF"; ';' (or ',' or '.') before the frames marks drop-frame and is refused
  // at a non-drop rate. At a drop-frame rate ':' is accepted too, since many devices write it.
  // Throws swh::Error (parse_error) naming the column and the valid range.
  static Timecode parse(std::string_view text, const FrameRate& rate);
  // The label of frame `frame_count` since midnight; any integer, wrapped into one day.
  static Timecode from_frame_count(std::int64_t frame_count, const FrameRate& rate);
  // Builds a label from its fields; throws swh::Error (invalid_argument) if it does not exist.
  static Timecode of(int hours, int minutes, int seconds, int frames, const FrameRate& rate);

  std::int64_t frame_count() const;  // frames since 00:00:00:00
  std::string to_string() const;     // "01:00:00;00" (';' for drop-frame)

  friend bool operator==(const Timecode&, const Timecode&) = default;
};

// Frame labels in one day at the rate: 2 589 408 at 29.97df, 2 592 000 at 30.
std::int64_t frames_per_day(const FrameRate& rate);

// The label `delta` frames after `tc` (before, if negative), wrapping at midnight.
Timecode add_frames(const Timecode& tc, std::int64_t delta);

// Frames from `from` forward to `to`, in [0, frames_per_day): a take that starts at
// 23:59:50:00 and ends at 00:00:10:00 lasts 20 seconds, not minus a day. Both must share a rate.
std::int64_t frames_forward(const Timecode& from, const Timecode& to);

}  // namespace swh
