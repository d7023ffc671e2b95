// One name table per kind: the text that names each value of an enum in files, the catalog and
// JSON, and the way back. A kind's header defines its table once; everything else asks it.
//
//   enum class Fruit { apple, pear };
//   inline constexpr EnumNames<Fruit, 2> kFruitNames{"fruit", {"apple", "pear"}};
//   kFruitNames[Fruit::pear]          // "pear"
//   kFruitNames.find("apple")         // Fruit::apple; std::nullopt for a name not in the table
//   kFruitNames.parse("plum", where)  // throws swh::Error naming the fruits there are
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "swh/error.hpp"

namespace swh {

// The values of Enum are 0, 1, ... N - 1, in the order of their names.
template <typename Enum, std::size_t N>
class EnumNames {
 public:
  constexpr EnumNames(std::string_view what, std::array<std::string_view, N> names)
      : what_(what), names_(names) {}

  constexpr std::string_view operator[](Enum value) const {
    return names_[static_cast<std::size_t>(value)];
  }

  constexpr std::optional<Enum> find(std::string_view name) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (names_[i] == name) return static_cast<Enum>(i);
    }
    return std::nullopt;
  }

  // The value named, or swh::Error (format_error) at `where` listing the names there are.
  Enum parse(std::string_view name, const ErrorPosition& where = {}) const {
    if (std::optional<Enum> value = find(name)) return *value;
    throw Error(Errc::format_error,
                "'" + std::string(name) + "' is not a " + std::string(what_) + " swh knows", where,
                "use one of: " + list());
  }

  std::string list() const {  // "apple, pear"
    std::string out;
    for (std::string_view name : names_) {
      if (!out.empty()) out += ", ";
      out += name;
    }
    return out;
  }

  constexpr const std::array<std::string_view, N>& names() const { return names_; }

 private:
  std::string_view what_;
  std::array<std::string_view, N> names_;
};

}  // namespace swh
