// Proposals scored against a simulated take's truth (simulate/session.hpp writes truth.json):
// per phrase, whether the best-ranked pitch-accent candidate lies within 50 ms of the accent;
// per gesture, whether a stroke proposal of its arm lies within 50 ms of its stroke peak, and
// how many of its phase boundaries the proposal of that gesture has within 100 ms.
//
//   ProposalScore s = score_against_truth(catalog.proposals().of_run(run),
//   "S01_L001_T01/truth.json"); s.accents_met, s.phrases
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "store/catalog.hpp"
#include "swh/gesture_class.hpp"

namespace swh::simulate {

struct ProposalScore {
  std::size_t phrases = 0, accents_met = 0;
  std::size_t gestures = 0, strokes_met = 0;
  std::size_t phase_boundaries = 0, phase_boundaries_met = 0;
  std::vector<double> accent_errors_s, stroke_errors_s;  // absolute, one per phrase, gesture
  std::vector<std::string> misses;  // "L001_T01 phrase 1: accent at 3.134 s, proposed 2.844 s"

  ProposalScore& operator+=(const ProposalScore& other);
};

// Throws swh::Error (not_found, parse_error) for a truth file that cannot be read.
ProposalScore score_against_truth(const std::vector<store::ProposalRecord>& proposals,
                                  const std::string& truth_file, const std::string& take);

// The truth file of a take in the folder `swh simulate` wrote ("S01_L001_T01/truth.json" for
// take L001_T01). Throws swh::Error (not_found).
std::string truth_file_for(const std::string& simulated_folder, const std::string& take);

// The class of the gesture the simulator performed in each phrase of a take, by phrase
// position. Throws swh::Error (not_found, parse_error).
std::map<int, GestureClass> truth_gesture_classes(const std::string& truth_file);

}  // namespace swh::simulate
