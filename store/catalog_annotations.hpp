// The catalog's annotations by analysts: items and their changes, appended with versions, and
// the states derived from them (tables annotation_items, annotation_changes).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/annotation_action.hpp"
#include "store/annotation_kind.hpp"
#include "store/catalog_part.hpp"

namespace swh::store {

// What analysts annotate: a proposal they changed, a point or span they added, a phrase's
// gesture class, a note. Its history is a list of changes; its state is the latest change.
struct AnnotationItemRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t proposal_id = 0;  // 0: added by an analyst
  AnnotationKind kind = AnnotationKind::pitch_accent;
  int phrase = -1;
  std::string side;
  std::string created_at;
};

// One change to an item, appended. `base_version` is the version the analyst changed (0: the
// item as proposed or just added); when it is not the latest, the change conflicts with one
// made meanwhile: both are kept and the item is listed until a change based on the latest
// version resolves it.
struct AnnotationChangeRecord {
  std::int64_t id = 0;
  std::int64_t item_id = 0;
  int version = 0;       // this change makes the item's version
  int base_version = 0;  // the version the analyst saw
  bool conflict = false;
  std::string analyst;
  AnnotationAction action = AnnotationAction::added;
  double time_s = 0, end_s = 0;  // where the item now is
  std::string label;             // a class, a note's text, an added point's label
  std::string note;
  // Where it came from: "textgrid FILE", "eaf FILE", "demo analyst (automatic)".
  std::string source;
  std::string at;
};

// An item as it stands: its latest change, or the proposal it was made from when none.
struct AnnotationState {
  AnnotationItemRecord item;
  int version = 0;
  std::optional<AnnotationAction> state;  // the latest change's action; none: as proposed
  double time_s = 0, end_s = 0;
  std::string label;
  std::string analyst;    // of the latest change
  bool conflict = false;  // its latest change conflicts with one made meanwhile
  double score = 0;       // of the proposal it was made from
  int rank = 0;
};

class AnnotationTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  // The item of a proposal, made on first use.
  std::int64_t item_of_proposal(std::int64_t proposal_id);
  std::int64_t add_item(const AnnotationItemRecord& item);
  std::optional<AnnotationItemRecord> item(std::int64_t item_id);
  // Appends a change to an item: its version is the next, and it conflicts when its base is not
  // the latest version. Returns the change as stored.
  AnnotationChangeRecord add_change(AnnotationChangeRecord change);
  std::vector<AnnotationChangeRecord> changes(std::int64_t item_id);  // oldest first
  std::optional<AnnotationState> state(std::int64_t item_id);
  // An item as it stood at a version of its history (0: as proposed).
  std::optional<AnnotationState> state_at(std::int64_t item_id, int version);
  // Every item of a take as it stands: the latest run's proposals (as proposed when no analyst
  // changed them) and the items analysts added, by kind, phrase and time.
  std::vector<AnnotationState> of_take(std::int64_t take_id);
  // How many of a take's items analysts have changed: proposals of any run, points they added,
  // gesture classes, notes.
  std::int64_t changed_items(std::int64_t take_id);
};

}  // namespace swh::store
