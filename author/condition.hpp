// IF: conditions of a grammar: `name(cxt)` features, literals, = != and or not ( ), parsed to a
// small expression tree, printed canonically (for stable edge ids) and evaluated against an
// application context. grammar.md, "Conditions (IF:)", fixes the semantics.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "author/context.hpp"
#include "swh/error.hpp"

namespace swh::author {

struct Operand {
  enum class Kind { feature, literal };
  Kind kind = Kind::literal;
  std::string text;  // the feature name, or the literal's value without quotes

  std::string to_string() const;  // "error-type(cxt)", "late", "\"two words\""
  friend bool operator==(const Operand&, const Operand&) = default;
};

class Condition {
 public:
  enum class Op { truthy, equal, not_equal, all_of, any_of, negate };
  struct Node {
    Op op;
    Operand left, right;        // truthy uses left; equal and not_equal both
    std::vector<int> children;  // all_of, any_of: two or more; negate: one
  };

  // Parses the text of an IF: clause. `where` is the position of its first character (file,
  // line, column); errors point into the text from there and say what to write.
  static Condition parse(std::string_view text, const ErrorPosition& where);

  bool evaluate(const Context& cxt) const;
  // Canonical text: single spaces, the fewest parentheses, quoted literals only where needed.
  std::string to_string() const;
  // Feature names in order of first use.
  std::vector<std::string> features() const;

  const std::vector<Node>& nodes() const { return nodes_; }
  int root() const { return root_; }

 private:
  friend class ConditionParser;
  bool evaluate(int node, const Context& cxt) const;
  std::string to_string(int node, int parent_precedence) const;

  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace swh::author
