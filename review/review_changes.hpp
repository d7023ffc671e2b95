// What an analyst's edited file (TextGrid, EAF) changes, before it is stored: each change
// names the item (a proposal, an item an analyst added, a phrase's gesture class), the version
// of it the file was exported with, and what now stands there. Applying them appends each as a
// change of its item in one transaction (store/catalog.hpp): a change made on an older version
// than the catalog now holds is kept and listed as a conflict, never lost.
//
//   std::vector<PlannedChange> plan = import_textgrid(store, take, bytes, "take.TextGrid");
//   for (const PlannedChange& c : plan) describe(c);   // --dry-run
//   apply_changes(store.catalog(), take, plan, "ana", "textgrid take.TextGrid");
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "review/take_analysis.hpp"
#include "store/catalog.hpp"
#include "swh/gesture_class.hpp"

namespace swh::review {

struct PlannedChange {
  std::int64_t proposal_id = 0;  // the proposal changed, or
  std::int64_t item_id = 0;      // the item changed (0 with proposal_id 0: a new item)
  store::AnnotationKind kind = store::AnnotationKind::pitch_accent;
  int phrase = -1;
  std::string side;
  int base_version = 0;
  store::AnnotationAction action = store::AnnotationAction::added;
  double from_s = 0, to_s = 0;   // where it was (moved), for the report
  double time_s = 0, end_s = 0;  // where it now is
  std::string label;
};

// A change to an item as it stands — its ids, kind, phrase, side and version — leaving it where
// it is with its label, by `action`: what an analyst who decides on it without moving it makes.
PlannedChange change_of(const store::AnnotationState& state, store::AnnotationAction action);

// One line for the report: "moved pitch accent #p12 (phrase 1) 3.134 s -> 3.150 s".
std::string describe(const PlannedChange& change);

struct AppliedChanges {
  std::size_t changes = 0, conflicts = 0;
  std::vector<std::int64_t> items;  // per change, the item it was stored on (made when new)
};

// The source an import's changes are stored with (`apply_changes`): "textgrid PATH" or
// "eaf PATH", the path absolute, so that importing the same file again knows its own changes.
std::string import_source(std::string_view format, const std::string& path);

// Throws swh::Error (not_found) for a proposal or item the catalog lacks; nothing is stored
// then.
AppliedChanges apply_changes(store::Catalog& catalog, const store::TakeRecord& take,
                             const std::vector<PlannedChange>& changes, const std::string& analyst,
                             const std::string& source);

// Tier names, the contract between export and import (TextGrid tiers, EAF tier ids).
inline constexpr const char* kTierSwh = "swh";
inline constexpr const char* kTierPhrases = "phrases";
inline constexpr const char* kTierWords = "words";
inline constexpr const char* kTierPhones = "phones";
inline constexpr const char* kTierAccents = "pitch accents";
inline constexpr const char* kTierStrokes = "strokes";
inline constexpr const char* kTierGestureClass = "gesture class";
inline constexpr const char* kTierNotes = "notes";  // EAF only: analysts' notes, free text

// What an exported file holds once read back, whatever its format.
struct ReviewMarks {
  std::string format;  // "TextGrid", "EAF": for messages
  std::string header;  // the swh header (review_header) the file was exported with
  std::optional<double> end_s;
  std::vector<std::string> words;
  struct Point {
    double time_s = 0;
    std::string label;
  };
  struct Span {
    double start_s = 0, end_s = 0;
    std::string label;
  };
  std::optional<std::vector<Point>> accents, strokes;  // none: the tier is gone
  std::optional<std::vector<Span>> classes;
  // Tiers only an EAF has: each hand's gesture phases and the notes. None: the file has no
  // such tier (a TextGrid, an older export), and nothing of that kind changes.
  std::optional<std::vector<Span>> phases_left, phases_right, notes;
  // A point an analyst did not touch comes back within this of where it was (a TextGrid keeps
  // many digits, an EAF milliseconds).
  double unmoved_s = 0.0005;
};

// The header every exported file carries: session, take, alignment and the version of every
// item exported ("swh review | session day1 | take L001_T01 v1 | alignment 5 | items p12.0").
std::string review_header(const TakeAnalysis& analysis,
                          const std::vector<store::AnnotationState>& items,
                          const std::string& session);

// The changes a file read back makes: each item is compared with the file as it was exported
// (the item at the version the header names), so that an old file changes only what its
// analyst changed. Points: moved, state word changed ("ok", "x"), deleted (rejected), added;
// classes typed; phases and notes (spans without keys, matched by place and label): moved or
// resized, their text changed (notes), deleted (rejected), added. Throws swh::Error: conflict for a
// file of another take or an older alignment, or one edited beyond recognition (its words or its
// length changed, a tier gone), saying what differs; invalid_argument for a label swh cannot read.
std::vector<PlannedChange> marks_changes(store::Catalog& catalog, const TakeAnalysis& analysis,
                                         const std::string& session, const ReviewMarks& marks,
                                         const std::string& source);

// The state an analyst's word means: "confirmed" for confirmed, confirm, ok, yes, y; "rejected"
// for rejected, reject, no, n, x; "proposed" for proposed; empty for anything else.
std::string state_of_word(std::string word);
// A gesture class as typed: descriptive (d, desc), expressive (e, expr); none for anything else.
std::optional<GestureClass> gesture_class_of(std::string text);

// A point's label in an exported file: state, score and rank of a proposal, its word (an
// accent) or side (a stroke), its key: "proposed 0.74 r1 long #p12.0".
std::string point_label(const store::AnnotationState& state);

// How items are named in exported files: "p12.0" (proposal 12 at version 0), "i7.2" (item 7
// at version 2).
std::string item_key(const store::AnnotationState& state);
struct ItemKey {
  bool proposal = false;
  std::int64_t id = 0;
  int version = 0;
};
// The key at the end of a label ("proposed 0.74 long #p12.0"); false when there is none.
bool parse_item_key(const std::string& label, ItemKey& key);

}  // namespace swh::review
