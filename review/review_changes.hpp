// What an analyst's edited file (TextGrid, EAF) changes, before it is stored: each change
// names the item (a proposal, an item an analyst added, a phrase's gesture class), the version
// of it the file was exported with, and what now stands there. Applying them appends each as a
// change of its item in one transaction (db/catalog.hpp): a change made on an older version
// than the catalog now holds is kept and listed as a conflict, never lost.
//
//   std::vector<PlannedChange> plan = import_textgrid(store, take, bytes, "take.TextGrid");
//   for (const PlannedChange& c : plan) describe(c);   // --dry-run
//   apply_changes(store.catalog(), take, plan, "ana", "textgrid take.TextGrid");
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/catalog.hpp"

namespace swh::review {

struct PlannedChange {
  std::int64_t proposal_id = 0;  // the proposal changed, or
  std::int64_t item_id = 0;      // the item changed (0 with proposal_id 0: a new item)
  std::string kind;              // of a new item: "pitch_accent", "stroke", "gesture_class", ...
  int phrase = -1;
  std::string side;
  int base_version = 0;
  std::string action;            // "added", "confirmed", "moved", "rejected", "classified"
  double from_s = 0, to_s = 0;   // where it was (moved), for the report
  double time_s = 0, end_s = 0;  // where it now is
  std::string label;
};

// One line for the report: "moved pitch accent #p12 (phrase 1) 3.134 s -> 3.150 s".
std::string describe(const PlannedChange& change);

struct AppliedChanges {
  std::size_t changes = 0, conflicts = 0;
};

// Throws swh::Error (not_found) for a proposal or item the catalog lacks; nothing is stored
// then.
AppliedChanges apply_changes(db::Catalog& catalog, const db::TakeRecord& take,
                             const std::vector<PlannedChange>& changes, const std::string& analyst,
                             const std::string& source);

// How items are named in exported files: "p12.0" (proposal 12 at version 0), "i7.2" (item 7
// at version 2).
std::string item_key(const db::AnnotationState& state);
struct ItemKey {
  bool proposal = false;
  std::int64_t id = 0;
  int version = 0;
};
// The key at the end of a label ("proposed 0.74 long #p12.0"); false when there is none.
bool parse_item_key(const std::string& label, ItemKey& key);

}  // namespace swh::review
