// A take for review in Praat: a TextGrid on the take's clock with interval tiers for its
// phrases (with their network edge ids), words and phones, point tiers for the pitch-accent
// and stroke proposals (state, score and key in each label: "proposed 0.74 long #p12.0"),
// and an interval tier for each phrase's gesture class. An edited TextGrid read back becomes
// analysts' changes: a point moved, its state word changed ("confirmed", "rejected"), a point
// deleted (rejected), a point added, a class typed.
//
// The "swh" tier names the session, take, alignment and the version of every item exported, so
// that a file of another take, of an older alignment, or edited beyond recognition (its words
// or its length changed) is refused, and a change made on an old version is told from one made
// on the latest.
//
//   std::string text = review_textgrid(analysis, catalog.annotations(take.id), "day1");
//   std::vector<PlannedChange> plan = textgrid_changes(catalog, analysis, "day1", bytes, "a.TextGrid");
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "db/catalog.hpp"
#include "review/review_changes.hpp"
#include "review/take_analysis.hpp"

namespace swh::review {

// Tier names, the contract between export and import.
inline constexpr const char* kTierSwh = "swh";
inline constexpr const char* kTierPhrases = "phrases";
inline constexpr const char* kTierWords = "words";
inline constexpr const char* kTierPhones = "phones";
inline constexpr const char* kTierAccents = "pitch accents";
inline constexpr const char* kTierStrokes = "strokes";
inline constexpr const char* kTierGestureClass = "gesture class";

// Praat's long text format, UTF-8. Throws swh::Error (invalid_argument) for a take that is not
// aligned.
std::string review_textgrid(const TakeAnalysis& analysis,
                            const std::vector<db::AnnotationState>& items,
                            const std::string& session);

// The changes an edited TextGrid (long or short format, UTF-8 or UTF-16) makes: each item is
// compared with the file as it was exported (the item at the version the file names), so that
// an old file changes only what its analyst changed. Throws swh::Error: parse_error for a file
// that is not a TextGrid; conflict for one of another take or an older alignment, or one edited
// beyond recognition, saying what differs; invalid_argument for a label swh cannot read.
std::vector<PlannedChange> textgrid_changes(db::Catalog& catalog, const TakeAnalysis& analysis,
                                            const std::string& session, std::string_view bytes,
                                            const std::string& source);

// The state an analyst's word means: "confirmed" for confirmed, confirm, ok, yes, y; "rejected"
// for rejected, reject, no, n, x; "proposed" for proposed; empty for anything else.
std::string state_of_word(std::string word);
// A gesture class as typed: "descriptive" (d, desc), "expressive" (e, expr), or empty.
std::string gesture_class_of(std::string text);

}  // namespace swh::review
