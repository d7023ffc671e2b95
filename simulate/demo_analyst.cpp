// The automatic stand-in for analysts.
#include "simulate/demo_analyst.hpp"

#include <map>
#include <set>

#include "review/review_changes.hpp"
#include "simulate/truth_score.hpp"
#include "store/session.hpp"

namespace swh::simulate {
namespace {

review::PlannedChange confirm(const store::AnnotationState& s) {
  return review::change_of(s, store::AnnotationAction::confirmed);
}

}  // namespace

AutomaticReview confirm_automatically(store::Store& store, const std::string& session_name,
                                      const std::string& simulated_folder) {
  store::Catalog& catalog = store.catalog();
  const store::SessionRecord session = store::require_session(store, session_name);
  AutomaticReview done;
  for (const store::TakeRecord& take : catalog.takes().latest_versions(session.id)) {
    const std::optional<store::ProposalRunRecord> run = catalog.proposals().latest_run(take.id);
    if (!run) continue;
    ++done.takes;
    std::map<std::int64_t, int> gesture_of;  // proposal id -> gesture
    for (const store::ProposalRecord& p : catalog.proposals().of_run(run->id))
      gesture_of[p.id] = p.gesture;
    const std::vector<store::AnnotationState> states = catalog.annotations().of_take(take.id);

    // What a person already decided, per kind and phrase, is theirs.
    std::set<std::pair<store::AnnotationKind, int>> decided;
    for (const store::AnnotationState& s : states)
      if (s.state.has_value()) decided.insert({s.item.kind, s.item.phrase});
    std::map<std::pair<store::AnnotationKind, int>, const store::AnnotationState*> best;
    for (const store::AnnotationState& s : states) {
      if (s.state.has_value() || s.item.phrase < 0 || decided.count({s.item.kind, s.item.phrase}))
        continue;
      if (s.item.kind != store::AnnotationKind::pitch_accent &&
          s.item.kind != store::AnnotationKind::stroke)
        continue;
      const store::AnnotationState*& b = best[{s.item.kind, s.item.phrase}];
      if (!b || s.rank < b->rank) b = &s;
    }
    std::vector<review::PlannedChange> changes;
    std::set<int> confirmed_gestures;
    for (const auto& [key, s] : best) {
      changes.push_back(confirm(*s));
      if (key.first == store::AnnotationKind::pitch_accent) {
        ++done.accents;
      } else {
        ++done.strokes;
        confirmed_gestures.insert(gesture_of[s->item.proposal_id]);
      }
    }
    for (const store::AnnotationState& s : states) {
      if (s.state.has_value() || decided.count({s.item.kind, s.item.phrase})) continue;
      if (s.item.kind == store::AnnotationKind::phase &&
          confirmed_gestures.count(gesture_of[s.item.proposal_id])) {
        changes.push_back(confirm(s));
        ++done.phases;
      } else if (s.item.kind == store::AnnotationKind::transition) {
        changes.push_back(confirm(s));
        ++done.transitions;
      }
    }
    if (!simulated_folder.empty()) {
      const std::vector<store::AlignedPhraseRecord> phrases =
          catalog.alignments().phrases(run->alignment_id);
      for (const auto& [phrase, gesture_class] :
           truth_gesture_classes(truth_file_for(simulated_folder, take.name))) {
        if (phrase < 0 || static_cast<std::size_t>(phrase) >= phrases.size() ||
            decided.count({store::AnnotationKind::gesture_class, phrase}))
          continue;
        review::PlannedChange c;
        c.kind = store::AnnotationKind::gesture_class;
        c.phrase = phrase;
        c.action = store::AnnotationAction::classified;
        c.time_s = phrases[static_cast<std::size_t>(phrase)].start_s;
        c.end_s = phrases[static_cast<std::size_t>(phrase)].end_s;
        c.label = kGestureClassNames[gesture_class];
        changes.push_back(c);
        ++done.classes;
      }
    }
    if (!changes.empty()) review::apply_changes(catalog, take, changes, kDemoAnalyst, "automatic");
  }
  return done;
}

}  // namespace swh::simulate
