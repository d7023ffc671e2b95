// Praat TextGrids: written in Praat's long text format (UTF-8), read in the long and the short
// text formats, UTF-8 or UTF-16 (Praat's default when a label is not ASCII), with or without a
// byte-order mark. Interval tiers and point ("text") tiers.
//
//   TextGrid grid = read_textgrid("take.TextGrid");
//   const TextGridTier* words = grid.tier("words");
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swh::formats {

struct TextGridInterval {
  double start_s = 0, end_s = 0;
  std::string text;
};

struct TextGridPoint {
  double time_s = 0;
  std::string mark;
};

struct TextGridTier {
  std::string name;
  bool is_points = false;  // a TextTier of points, else an IntervalTier
  std::vector<TextGridInterval> intervals;
  std::vector<TextGridPoint> points;
};

struct TextGrid {
  double start_s = 0, end_s = 0;
  std::vector<TextGridTier> tiers;
  std::vector<std::string> warnings;  // what was read though it looked wrong (an encoding)
  const TextGridTier* tier(std::string_view name) const;  // nullptr when absent
};

// Long text format. Gaps between intervals are filled with empty intervals, as Praat requires
// an interval tier to cover the whole grid.
std::string textgrid_text(const TextGrid& grid);

// Throws swh::Error (parse_error with the line) for text that is not a TextGrid.
TextGrid parse_textgrid(std::string_view bytes, const std::string& source);
TextGrid read_textgrid(const std::string& path);

}  // namespace swh::formats
