// What a proposal or an analyst's annotation item is. The proposer makes the first four (points
// and spans on a take's clock); analysts also add them, classify a phrase's gesture and note.
#pragma once

#include "swh/enum_names.hpp"

namespace swh::store {

enum class AnnotationKind { pitch_accent, stroke, phase, transition, gesture_class, note };

inline constexpr EnumNames<AnnotationKind, 6> kAnnotationKindNames{
    "annotation kind", {"pitch_accent", "stroke", "phase", "transition", "gesture_class", "note"}};

// As JSON (nlohmann::json, found by ADL), a kind is its name, never its number.
template <typename Json>
void to_json(Json& json, AnnotationKind value) {
  json = kAnnotationKindNames[value];
}

}  // namespace swh::store
