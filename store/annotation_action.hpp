// What an analyst's change does to an annotation item. An item that no change touched is as
// proposed: its state is an empty std::optional<AnnotationAction>, named "proposed". A change
// that takes an analyst's decision back (an undo) to where the proposal put the item is
// `reverted`: the item is then as proposed again, its history kept.
#pragma once

#include <optional>
#include <string_view>

#include "swh/enum_names.hpp"

namespace swh::store {

enum class AnnotationAction { added, confirmed, moved, rejected, classified, noted, reverted };

inline constexpr EnumNames<AnnotationAction, 7> kAnnotationActionNames{
    "annotation action",
    {"added", "confirmed", "moved", "rejected", "classified", "noted", "reverted"}};

// As JSON (nlohmann::json, found by ADL), a kind is its name, never its number.
template <typename Json>
void to_json(Json& json, AnnotationAction value) {
  json = kAnnotationActionNames[value];
}

inline constexpr std::string_view kProposedStateName = "proposed";

// An item's state as named in JSON and files: its latest change's action, or "proposed".
constexpr std::string_view state_name(std::optional<AnnotationAction> state) {
  return state ? kAnnotationActionNames[*state] : kProposedStateName;
}

}  // namespace swh::store
