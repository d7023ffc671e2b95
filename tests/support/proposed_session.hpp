// The tutor session in a fresh store with some of the simulator's takes ingested, aligned and
// proposed: where the review, agreement and studio tests begin.
#pragma once

#include <string>
#include <vector>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "ingest/take_ingest.hpp"
#include "review/session_proposals.hpp"
#include "support/simulated_session.hpp"

namespace swh::testing {

// `takes`: the simulated takes' folders, "S01_L001_T01".
inline store::Store proposed_tutor_store(const std::string& folder,
                                         const std::vector<std::string>& takes) {
  store::Store store = tutor_store(folder);
  for (const std::string& take : takes) {
    ingest::IngestRequest r;
    r.session = "day1";
    r.paths = {simulated_session() + "/" + take};
    ingest::ingest_take(store, r);
  }
  align::Aligner aligner;
  align::align_session(store, aligner, "day1", {});
  review::propose_session(store, "day1", {});
  return store;
}

}  // namespace swh::testing
