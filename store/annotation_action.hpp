// What an analyst's change does to an annotation item. An item that no change touched is as
// proposed: its state is an empty std::optional<AnnotationAction>, named "proposed".
#pragma once

#include <optional>
#include <string_view>

#include "swh/enum_names.hpp"

namespace swh::store {

enum class AnnotationAction { added, confirmed, moved, rejected, classified, noted };

inline constexpr EnumNames<AnnotationAction, 6> kAnnotationActionNames{
    "annotation action", {"added", "confirmed", "moved", "rejected", "classified", "noted"}};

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
