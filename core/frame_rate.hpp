// Video and timecode frame rates: an exact rate plus the drop-frame flag.
//
// SMPTE timecode counts frame *labels* at a whole number of labels per second (the nominal
// rate: 30 for 29.97). Drop-frame timecode skips labels 00 and 01 (00–03 at 59.94) at the start
// of every minute except each tenth, so that labels stay within 0.1 frame per ten minutes of
// wall-clock time.
#pragma once

#include <string>
#include <string_view>

#include "core/rational.hpp"

namespace swh {

struct FrameRate {
  Rational fps{25, 1};  // exact frames per second, e.g. 30000/1001
  bool drop_frame = false;

  // Frame labels per second of timecode: fps rounded to an integer (30 for 29.97).
  int nominal() const;
  // Labels skipped at the start of each minute not divisible by ten: 0, 2 (29.97) or 4 (59.94).
  int dropped_per_minute() const;
  // The canonical name: "23.976", "24", "25", "29.97df", "29.97ndf", "30", "50", "59.94df",
  // "59.94ndf", "60"; any other valid rate as its ratio ("48", "120000/1001").
  std::string name() const;

  friend bool operator==(const FrameRate&, const FrameRate&) = default;

  // Builds a rate and checks that SMPTE timecode exists for it: fps a whole number from 1 to
  // 1000, or an NTSC rate N×1000/1001; drop-frame only at 30000/1001 and 60000/1001.
  static FrameRate of(Rational fps, bool drop_frame);

  // Parses a rate as people and files write it: "25", "23.976", "23.98", "24000/1001",
  // "29.97df", "29.97 DF", "29.97ndf", "30000/1001 drop", "59.94nd". A bare 29.97 or 59.94 is
  // refused as ambiguous: drop-frame or not changes every timecode label.
  static FrameRate parse(std::string_view text);
};

namespace rates {
inline const FrameRate fps23_976 = FrameRate::of(Rational::of(24000, 1001), false);
inline const FrameRate fps24 = FrameRate::of(Rational::of(24), false);
inline const FrameRate fps25 = FrameRate::of(Rational::of(25), false);
inline const FrameRate fps29_97_df = FrameRate::of(Rational::of(30000, 1001), true);
inline const FrameRate fps29_97_ndf = FrameRate::of(Rational::of(30000, 1001), false);
inline const FrameRate fps30 = FrameRate::of(Rational::of(30), false);
inline const FrameRate fps50 = FrameRate::of(Rational::of(50), false);
inline const FrameRate fps59_94_df = FrameRate::of(Rational::of(60000, 1001), true);
inline const FrameRate fps59_94_ndf = FrameRate::of(Rational::of(60000, 1001), false);
inline const FrameRate fps60 = FrameRate::of(Rational::of(60), false);
}  // namespace rates

}  // namespace swh
