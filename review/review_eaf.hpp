// A take for review in ELAN: an EAF 3.0 document on the take's clock with the take's audio
// (and its camcorder video, placed by its sync) as media, the hands' effort as a linked
// time-series file, and the tiers of the TextGrid (review/review_textgrid.hpp) — phrases with
// edge ids, words, phones, pitch accents and strokes (each point a 20 ms annotation centred on
// it, its label "proposed 0.74 r1 long #p12.0"), the gesture class of each phrase from a
// controlled vocabulary — plus each hand's gesture phases in ELAN's gesture vocabulary
// (preparation, stroke, hold, retraction) and the analysts' notes. An edited document read back
// becomes analysts' changes, as a TextGrid does, phases and notes included.
//
//   EafExport e = review_eaf(analysis, catalog.annotations().of_take(take.id), "day1", media);
//   write_file("L001_T01.eaf", e.eaf);  write_file("L001_T01_effort.csv", e.effort_csv);
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "formats/eaf.hpp"
#include "review/review_changes.hpp"
#include "store/store.hpp"

namespace swh::review {

inline constexpr const char* kTierPhasesLeft = "gesture phases left";
inline constexpr const char* kTierPhasesRight = "gesture phases right";

struct EafExport {
  std::string eaf;
  std::string effort_csv;  // time_s on the take's clock, each hand's speed and energy; empty
                           // without motion
};

// `media`: the take's audio first (its time origin none: it is the clock), then any other
// media with their time origins. `effort_file`: the absolute path the CSV is written to,
// beside the document. Throws swh::Error (invalid_argument) for a take that is not aligned.
EafExport review_eaf(const TakeAnalysis& analysis, const std::vector<store::AnnotationState>& items,
                     const std::string& session, const std::vector<formats::EafMedia>& media,
                     const std::string& effort_file);

// The take's media for ELAN: the audio at `audio_copy` (the copy exported beside the document),
// then its camcorder video (the stored file) with its time origin from the sync (an operator's
// override first): ELAN plays media time = document time + TIME_ORIGIN.
std::vector<formats::EafMedia> take_media(store::Store& store, const TakeAnalysis& analysis,
                                          const std::string& audio_copy);

// The changes an edited EAF makes (marks_changes). Throws swh::Error: parse_error for a file
// that is not an EAF, and as marks_changes does. What the file's reader warned of (an encoding) is
// appended to `warnings`.
std::vector<PlannedChange> eaf_changes(store::Catalog& catalog, const TakeAnalysis& analysis,
                                       const std::string& session, std::string_view bytes,
                                       const std::string& source,
                                       std::vector<std::string>* warnings = nullptr);

}  // namespace swh::review
