// The JSON of the aligner's results as `swh align` prints them, and the words read back from
// such a file (`swh align eval` compares them with gold boundaries).
//
//   nlohmann::json j = alignment_json(alignment, alignment_tokens(text));
//   nlohmann::json e = compare_boundaries(gold, test);   // BoundaryErrors, by ADL
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "align/aligner.hpp"
#include "align/evaluate.hpp"
#include "align/normalise.hpp"
#include "align/session_alignment.hpp"

namespace swh::align {

// `tokens` are those the alignment was made of: they give each word its written form.
nlohmann::json alignment_json(const Alignment& alignment, const std::vector<AlignedToken>& tokens);
// The words of an alignment JSON as alignment_json writes it (or the simulator's truth.json);
// throws swh::Error (parse_error) for anything else.
std::vector<TimedLabel> alignment_json_labels(const std::string& path);

void to_json(nlohmann::json& json, const BoundaryErrors& errors);
void to_json(nlohmann::json& json, const PhraseSpan& phrase);
void to_json(nlohmann::json& json, const TakeAlignment& take);

}  // namespace swh::align
