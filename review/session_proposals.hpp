// Proposals for the analysts of a session (`swh propose --session S`): for every aligned take,
// the candidate pitch accents of each phrase (prosody/prominence.hpp, with the lexical stress
// of its words), the gesture strokes of each hand with their phases and the calm points where
// one phrase's motion can be blended into the next (prosody/gestures.hpp), all on the take's
// clock and stored in the catalog as one run of the proposer, every item "proposed".
//
// Nothing an analyst decided is touched: runs are only ever appended, and a take an analyst has
// changed anything of (a proposal, an added point, a class) is not proposed again, even when
// forced.
//
//   for (const TakeProposals& t : propose_session(store, "day1", {})) t.accents;
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "review/take_analysis.hpp"
#include "store/catalog.hpp"
#include "store/store.hpp"

namespace swh::review {

// Stored with every run: a change to any proposal's method changes it.
inline constexpr const char* kProposerVersion =
    "swh-propose 1 (prominence 1, gestures 1, transitions 1)";

struct SessionProposeOptions {
  std::optional<std::string> take;  // one take ("L003_T02"), else all
  bool force = false;               // propose again what this version already proposed
};

struct TakeProposals {
  std::string take;
  bool proposed = false;  // a new run was stored
  bool skipped = false;   // this version already proposed from the same alignment and media
  bool decided = false;   // analysts have decided about its proposals: left as it is
  std::size_t phrases = 0, accents = 0, strokes = 0, transitions = 0;
  std::vector<std::string> notes;
};

// The proposals for one analysed take, as catalog rows (not yet stored).
std::vector<store::ProposalRecord> propose_take(const TakeAnalysis& analysis);

// Throws swh::Error: not_found (session, take, a stored object), and as analyse_take does.
std::vector<TakeProposals> propose_session(
    store::Store& store, const std::string& session, const SessionProposeOptions& options,
    const std::function<void(const std::string&)>& progress = {});

}  // namespace swh::review
