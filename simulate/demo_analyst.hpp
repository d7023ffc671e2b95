// An automatic stand-in for analysts, for the demo and for tests that need a reviewed session:
// in every proposed take it confirms each phrase's best-ranked pitch accent and stroke (with
// that gesture's phases) and every transition point, and classifies each phrase's gesture as
// a simulated session's truth says. What a person already decided is left alone. Every change
// is recorded under the analyst name kDemoAnalyst with source "automatic", so the catalog
// never passes it off as a person's judgement.
//
//   confirm_automatically(store, "day1", "/tmp/sim");   // truth from /tmp/sim/S01_L001_T01/...
#pragma once

#include <cstddef>
#include <string>

#include "store/store.hpp"

namespace swh::simulate {

inline constexpr const char* kDemoAnalyst = "demo analyst (automatic)";

struct AutomaticReview {
  std::size_t takes = 0, accents = 0, strokes = 0, phases = 0, transitions = 0, classes = 0;
};

// `simulated_folder`: the folder `swh simulate` wrote, whose takes' truth.json give the
// gesture classes; empty: no classes. Throws swh::Error (not_found) for an unknown session or a
// missing truth file, (parse_error) for one that is not a simulator's.
AutomaticReview confirm_automatically(store::Store& store, const std::string& session,
                                      const std::string& simulated_folder);

}  // namespace swh::simulate
