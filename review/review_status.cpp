// A session's review, take by take and analyst by analyst.
#include "review/review_status.hpp"

#include <set>

#include "review/review_changes.hpp"
#include "store/session.hpp"

namespace swh::review {

SessionReview review_status(store::Store& store, const std::string& session_name) {
  store::Catalog& catalog = store.catalog();
  const store::SessionRecord session = store::require_session(store, session_name);
  SessionReview out;
  for (const store::TakeRecord& take : catalog.takes().latest_versions(session.id)) {
    TakeReview& r = out.takes.emplace_back();
    r.take = take.name;
    const std::optional<store::ProposalRunRecord> run = catalog.proposals().latest_run(take.id);
    r.proposed = run.has_value();
    if (!run) continue;
    r.phrases = catalog.alignments().phrases(run->alignment_id).size();
    std::set<int> accented, classified;
    for (const store::AnnotationState& s : catalog.annotations().of_take(take.id)) {
      const bool decided = s.state.has_value();
      if (s.item.kind == store::AnnotationKind::pitch_accent ||
          s.item.kind == store::AnnotationKind::stroke) {
        r.proposals += s.item.proposal_id != 0;
        r.decided += s.item.proposal_id != 0 && decided;
      }
      if (s.item.kind == store::AnnotationKind::pitch_accent &&
          (s.state == store::AnnotationAction::confirmed ||
           s.state == store::AnnotationAction::moved ||
           s.state == store::AnnotationAction::added)) {
        accented.insert(s.item.phrase);
      }
      if (s.item.kind == store::AnnotationKind::gesture_class && !s.label.empty())
        classified.insert(s.item.phrase);
      if (s.conflict) {
        r.conflicts.push_back("#" + item_key(s) + " (" +
                              std::string(store::kAnnotationKindNames[s.item.kind]) + ", phrase " +
                              std::to_string(s.item.phrase) +
                              "): " + std::string(store::state_name(s.state)) + " by " + s.analyst +
                              " on an older version");
      }
      if (s.item.id == 0) continue;
      for (const store::AnnotationChangeRecord& c : catalog.annotations().changes(s.item.id))
        ++out.analysts[c.analyst];
    }
    accented.erase(-1);
    classified.erase(-1);
    r.phrases_with_accent = accented.size();
    r.phrases_classified = classified.size();
  }
  return out;
}

}  // namespace swh::review
