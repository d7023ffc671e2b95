// A simulated session's stages scored against the simulator's truth (each take's truth.json):
// how far the sync placed each stream from where the simulator put it, how far the aligner put
// each word's boundaries from the words spoken, and how the best proposals lie from the accents
// and strokes performed (simulate/truth_score.hpp). What `make demo` prints at its end.
//
//   SessionScore s = score_session(store, "demo", "/tmp/sim");
//   s.sync["video"].median_s(), s.word_boundaries.percentile_s(0.95), s.proposals.accents_met
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "simulate/truth_score.hpp"
#include "store/store.hpp"

namespace swh::simulate {

struct ErrorSpread {
  std::vector<double> errors_s;  // absolute
  double median_s() const { return percentile_s(0.5); }
  double percentile_s(double p) const;  // 0 when there are none
  double worst_s() const;
};

struct SessionScore {
  std::size_t takes = 0, takes_without_truth = 0;
  std::map<std::string, ErrorSpread> sync;  // by stream kind: "video", "markers", "motion"
  std::size_t words = 0, words_aligned = 0;
  ErrorSpread word_boundaries;  // each aligned word's start and end
  ProposalScore proposals;
};

// Takes without a truth file are counted, not scored. Throws swh::Error (not_found) for a
// session the store lacks.
SessionScore score_session(store::Store& store, const std::string& session,
                           const std::string& simulated_folder);

}  // namespace swh::simulate
