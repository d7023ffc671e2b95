// Alignment accuracy against gold boundaries: TIMIT's hand-labelled .wrd/.phn files (sample
// positions), TextGrid tiers, or swh's own alignment JSON. Every start and end of a word is a
// boundary; words are paired in order after matching their texts, so that a word missing on one
// side does not shift the rest.
//
//   BoundaryErrors e = compare_boundaries(read_timit_labels("sa1.wrd", 16000), test);
//   e.within_25ms   // share of boundaries within 25 ms
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/textgrid.hpp"

namespace swh::align {

struct TimedLabel {
  std::string label;
  double start_s = 0, end_s = 0;
};

// TIMIT "start end label" lines in samples at `sample_rate`; throws swh::Error (parse_error).
std::vector<TimedLabel> read_timit_labels(const std::string& path, int sample_rate = 16000);
// The non-empty intervals of a tier (silence labels "", "sil", "sp", "<sil>" dropped).
std::vector<TimedLabel> tier_labels(const formats::TextGrid& grid, const std::string& tier);
// Whatever the file is, by its name: .wrd/.phn, .TextGrid (tier `tier`), .json.
std::vector<TimedLabel> read_labels(const std::string& path, const std::string& tier = "words");

struct BoundaryErrors {
  std::size_t words = 0;         // paired
  std::size_t unmatched = 0;     // words on either side without a partner
  std::vector<double> errors_s;  // absolute, per boundary
  double within_10ms = 0, within_25ms = 0, within_50ms = 0;  // shares, 0–1
  double median_ms = 0, mean_ms = 0;
};

BoundaryErrors compare_boundaries(const std::vector<TimedLabel>& gold,
                                  const std::vector<TimedLabel>& test);
// Pools the boundaries of several comparisons.
BoundaryErrors pool(const std::vector<BoundaryErrors>& parts);

}  // namespace swh::align
