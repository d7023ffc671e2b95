// The class an analyst gives a phrase's gesture (the paper's section 3.2): descriptive
// gestures depict what is said, expressive ones its attitude. A unit without one is not
// classified.
#pragma once

#include <optional>
#include <string_view>

#include "swh/enum_names.hpp"

namespace swh {

enum class GestureClass { descriptive, expressive };

inline constexpr EnumNames<GestureClass, 2> kGestureClassNames{"gesture class",
                                                               {"descriptive", "expressive"}};

// As files and JSON write it: its name, or "" for a unit that is not classified.
constexpr std::string_view gesture_class_name(std::optional<GestureClass> gesture_class) {
  return gesture_class ? kGestureClassNames[*gesture_class] : std::string_view();
}

// As JSON (nlohmann::json, found by ADL), a kind is its name, never its number.
template <typename Json>
void to_json(Json& json, GestureClass value) {
  json = kGestureClassNames[value];
}

}  // namespace swh
