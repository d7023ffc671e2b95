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
//   std::string text = review_textgrid(analysis, catalog.annotations().of_take(take.id), "day1");
//   std::vector<PlannedChange> plan = textgrid_changes(catalog, analysis, "day1", bytes,
//   "a.TextGrid");
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "review/review_changes.hpp"
#include "review/take_analysis.hpp"
#include "store/catalog.hpp"

namespace swh::review {

// Praat's long text format, UTF-8. Throws swh::Error (invalid_argument) for a take that is not
// aligned.
std::string review_textgrid(const TakeAnalysis& analysis,
                            const std::vector<store::AnnotationState>& items,
                            const std::string& session);

// The changes an edited TextGrid (long or short format, UTF-8 or UTF-16) makes (marks_changes).
// Throws swh::Error: parse_error for a file that is not a TextGrid, and as marks_changes does. What
// the file's reader warned of (an encoding) is appended to `warnings`.
std::vector<PlannedChange> textgrid_changes(store::Catalog& catalog, const TakeAnalysis& analysis,
                                            const std::string& session, std::string_view bytes,
                                            const std::string& source,
                                            std::vector<std::string>* warnings = nullptr);

}  // namespace swh::review
