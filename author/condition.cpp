// Recursive-descent parser, canonical printer and evaluator of IF: conditions.
#include "author/condition.hpp"

#include "core/text.hpp"

namespace swh::author {
namespace {

constexpr const char* kConditionHint =
    "write e.g. IF: type(cxt) = action-error and not contrastive(cxt)";

bool is_keyword(std::string_view word) {
  return word == "and" || word == "or" || word == "not";
}

bool is_bare_char(std::string_view text, std::size_t pos) {
  char c = text[pos];
  // '#' would start a comment in a grammar file, so a literal holding it must be quoted.
  if (c == ' ' || c == '\t' || c == '(' || c == ')' || c == '"' || c == '=' || c == '#')
    return false;
  return !(c == '!' && pos + 1 < text.size() && text[pos + 1] == '=');
}

int precedence(Condition::Op op) {
  switch (op) {
    case Condition::Op::any_of:
      return 1;
    case Condition::Op::all_of:
      return 2;
    case Condition::Op::negate:
      return 3;
    default:
      return 4;
  }
}

}  // namespace

std::string Operand::to_string() const {
  if (kind == Kind::feature) return text + "(cxt)";
  bool bare = !text.empty() && !is_keyword(text) && text != "cxt";
  for (std::size_t i = 0; bare && i < text.size(); ++i) bare = is_bare_char(text, i);
  if (bare) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

class ConditionParser {
 public:
  ConditionParser(std::string_view text, const ErrorPosition& where) : text_(text), where_(where) {}

  Condition parse() {
    skip_space();
    if (pos_ >= text_.size()) throw error(pos_, "IF: needs a condition", kConditionHint);
    condition_.root_ = parse_or();
    skip_space();
    if (pos_ < text_.size()) {
      if (text_[pos_] == ')') throw error(pos_, "')' has no '(' to close", "remove it");
      throw error(pos_, "unexpected '" + std::string(peek_word()) + "' after a complete condition",
                  "join conditions with 'and' or 'or'");
    }
    return std::move(condition_);
  }

 private:
  Error error(std::size_t pos, const std::string& message, const std::string& hint) const {
    ErrorPosition at = where_;
    at.column = where_.column.value_or(1) + column_after(text_.substr(0, pos)) - 1;
    return Error(Errc::parse_error, message, at, hint);
  }

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }

  std::string_view peek_word() const {
    std::size_t end = pos_;
    while (end < text_.size() && is_bare_char(text_, end)) ++end;
    return end == pos_ ? text_.substr(pos_, 1) : text_.substr(pos_, end - pos_);
  }

  bool take_keyword(std::string_view keyword) {
    skip_space();
    if (peek_word() != keyword) return false;
    pos_ += keyword.size();
    return true;
  }

  int add(Condition::Node node) {
    condition_.nodes_.push_back(std::move(node));
    return static_cast<int>(condition_.nodes_.size()) - 1;
  }

  int parse_list(Condition::Op op, std::string_view keyword, int (ConditionParser::*next)()) {
    int first = (this->*next)();
    std::vector<int> children{first};
    while (take_keyword(keyword)) {
      skip_space();
      if (pos_ >= text_.size()) {
        throw error(pos_, "'" + std::string(keyword) + "' needs a condition after it",
                    kConditionHint);
      }
      children.push_back((this->*next)());
    }
    if (children.size() == 1) return first;
    return add({op, {}, {}, std::move(children)});
  }

  int parse_or() { return parse_list(Condition::Op::any_of, "or", &ConditionParser::parse_and); }
  int parse_and() { return parse_list(Condition::Op::all_of, "and", &ConditionParser::parse_not); }

  int parse_not() {
    if (take_keyword("not")) {
      skip_space();
      if (pos_ >= text_.size())
        throw error(pos_, "'not' needs a condition after it", kConditionHint);
      int child = parse_not();
      return add({Condition::Op::negate, {}, {}, {child}});
    }
    return parse_primary();
  }

  int parse_primary() {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      std::size_t open = pos_++;
      int inner = parse_or();
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != ')') {
        throw error(open, "'(' is never closed", "add ')' where the group ends");
      }
      ++pos_;
      return inner;
    }
    std::size_t left_at = pos_;
    Operand left = parse_operand();
    skip_space();
    Condition::Op op = Condition::Op::truthy;
    if (text_.substr(pos_, 2) == "!=") {
      op = Condition::Op::not_equal;
      pos_ += 2;
    } else if (pos_ < text_.size() && text_[pos_] == '=') {
      op = Condition::Op::equal;
      pos_ += 1;
      if (pos_ < text_.size() && text_[pos_] == '=') ++pos_;  // tolerate ==
    }
    if (op == Condition::Op::truthy) {
      if (left.kind == Operand::Kind::literal) {
        throw error(
            left_at, "'" + left.text + "' alone is not a condition",
            "test a feature with " + left.text + "(cxt), or compare one: name(cxt) = " + left.text);
      }
      return add({op, left, {}, {}});
    }
    skip_space();
    if (pos_ >= text_.size()) {
      throw error(pos_, "the comparison needs a right-hand side", kConditionHint);
    }
    std::size_t right_at = pos_;
    Operand right = parse_operand();
    if (left.kind == Operand::Kind::literal && right.kind == Operand::Kind::literal) {
      throw error(right_at,
                  "this compares two literals, " + left.to_string() + " and " + right.to_string() +
                      ", which never depends on the context",
                  "one side must be a feature, name(cxt)");
    }
    return add({op, left, right, {}});
  }

  Operand parse_operand() {
    skip_space();
    if (pos_ >= text_.size()) throw error(pos_, "expected a feature or a literal", kConditionHint);
    char c = text_[pos_];
    if (c == '"') return parse_quoted();
    if (c == ')' || c == '=' || c == '!') {
      throw error(pos_, "expected a feature or a literal, not '" + std::string(1, c) + "'",
                  kConditionHint);
    }
    std::size_t start = pos_;
    std::string_view word = peek_word();
    if (is_keyword(word)) {
      throw error(start, "'" + std::string(word) + "' is a keyword, not a value",
                  "quote it (\"" + std::string(word) + "\") to compare with the word itself");
    }
    pos_ += word.size();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      std::size_t open = pos_++;
      skip_space();
      std::string_view argument = peek_word();
      if (argument != "cxt") {
        throw error(pos_, "a feature is read from the context as " + std::string(word) + "(cxt)",
                    "write " + std::string(word) + "(cxt)");
      }
      pos_ += argument.size();
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != ')') {
        throw error(open, "'(' of " + std::string(word) + "(cxt) is never closed", "add ')'");
      }
      ++pos_;
      return {Operand::Kind::feature, std::string(word)};
    }
    return {Operand::Kind::literal, std::string(word)};
  }

  Operand parse_quoted() {
    std::size_t open = pos_++;
    std::string value;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) ++pos_;
      value += text_[pos_++];
    }
    if (pos_ >= text_.size()) throw error(open, "the quoted literal is never closed", "add '\"'");
    ++pos_;
    return {Operand::Kind::literal, value};
  }

  std::string_view text_;
  ErrorPosition where_;
  std::size_t pos_ = 0;
  Condition condition_;
};

Condition Condition::parse(std::string_view text, const ErrorPosition& where) {
  return ConditionParser(text, where).parse();
}

bool Condition::evaluate(const Context& cxt) const {
  return evaluate(root_, cxt);
}

bool Condition::evaluate(int index, const Context& cxt) const {
  const Node& node = nodes_[static_cast<std::size_t>(index)];
  auto compare = [&]() {
    bool left_feature = node.left.kind == Operand::Kind::feature;
    bool right_feature = node.right.kind == Operand::Kind::feature;
    if (left_feature && right_feature) return cxt.same(node.left.text, node.right.text);
    if (left_feature) return cxt.equals(node.left.text, node.right.text);
    return cxt.equals(node.right.text, node.left.text);
  };
  switch (node.op) {
    case Op::truthy:
      return cxt.truthy(node.left.text);
    case Op::equal:
      return compare();
    // A missing feature compared with != is true (grammar.md), which negating = gives.
    case Op::not_equal:
      return !compare();
    case Op::negate:
      return !evaluate(node.children[0], cxt);
    case Op::all_of:
      for (int child : node.children) {
        if (!evaluate(child, cxt)) return false;
      }
      return true;
    case Op::any_of:
      for (int child : node.children) {
        if (evaluate(child, cxt)) return true;
      }
      return false;
  }
  return false;
}

std::string Condition::to_string() const {
  return to_string(root_, 0);
}

std::string Condition::to_string(int index, int parent_precedence) const {
  const Node& node = nodes_[static_cast<std::size_t>(index)];
  std::string text;
  switch (node.op) {
    case Op::truthy:
      return node.left.to_string();
    case Op::equal:
      return node.left.to_string() + " = " + node.right.to_string();
    case Op::not_equal:
      return node.left.to_string() + " != " + node.right.to_string();
    case Op::negate:
      text = "not " + to_string(node.children[0], precedence(node.op));
      break;
    case Op::all_of:
    case Op::any_of:
      for (int child : node.children) {
        if (!text.empty()) text += node.op == Op::all_of ? " and " : " or ";
        // A nested list of the same kind needs its parentheses to keep its grouping visible.
        text += to_string(child, precedence(node.op) + 1);
      }
      break;
  }
  return precedence(node.op) < parent_precedence ? "(" + text + ")" : text;
}

std::vector<std::string> Condition::features() const {
  std::vector<std::string> names;
  auto note = [&names](const Operand& operand) {
    if (operand.kind != Operand::Kind::feature) return;
    for (const std::string& name : names) {
      if (name == operand.text) return;
    }
    names.push_back(operand.text);
  };
  // Nodes are stored children first; walk from the root to keep the order of the text.
  std::vector<int> stack{root_};
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    note(node.left);
    note(node.right);
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  return names;
}

}  // namespace swh::author
