// A character grammar (../shared/docs/grammar.md): productions with words, nonterminals and
// prosodic breaks, IF: conditions and AS: communicative functions, and the checks that make it
// well-formed (no recursion, everything reachable and productive).
//
//   GrammarCheck check = check_grammar(text, "tutor.grammar");  // every diagnostic
//   Grammar grammar = load_grammar("tutor.grammar");            // throws on the first error
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "author/condition.hpp"
#include "swh/error.hpp"

namespace swh::author {

struct Symbol {
  enum class Kind { word, nonterminal, pause };  // pause: the prosodic break % or ♣
  Kind kind = Kind::word;
  std::string text;      // as written
  int nonterminal = -1;  // index into Grammar::nonterminals when kind == nonterminal
  int line = 0, column = 0;
};

struct Production {
  int lhs = -1;             // index into Grammar::nonterminals
  std::vector<Symbol> rhs;  // empty for ε
  std::optional<Condition> condition;
  std::vector<std::string> functions;  // effective: declared or inherited; sorted, unique
  bool functions_inherited = false;    // taken from the sibling alternatives (grammar.md)
  int line = 0, column = 0;

  bool empty() const { return rhs.empty(); }
};

struct Grammar {
  std::string source;                          // file name, for messages
  std::vector<std::string> nonterminals;       // in order of first definition
  std::vector<Production> productions;         // in file order
  std::vector<std::vector<int>> alternatives;  // per nonterminal, its productions
  int start = 0;                               // `Start` if defined, else the first LHS

  // "Frame -> on that run %" for messages.
  std::string production_text(int production) const;
};

struct Diagnostic {
  enum class Severity { error, warning };
  Severity severity = Severity::error;
  ErrorPosition where;
  std::string message;
  std::string hint;

  std::string to_string() const;  // "tutor.grammar:4:9: error: message (hint)"
};

struct GrammarCheck {
  std::optional<Grammar> grammar;  // absent when there is any error
  std::vector<Diagnostic> diagnostics;

  bool ok() const { return grammar.has_value(); }
  std::size_t count(Diagnostic::Severity severity) const;
  // The grammar, or swh::Error (parse_error) with the first error and how many more there are.
  Grammar grammar_or_throw() &&;
};

// Parses and checks the whole text, collecting every error and warning.
GrammarCheck check_grammar(std::string_view text, std::string source);
// As check_grammar, but throws swh::Error (parse_error) with the first error.
Grammar parse_grammar(std::string_view text, std::string source);
// Reads the file (swh::Error not_found or io_error if it cannot) and parses it.
Grammar load_grammar(const std::string& path);

}  // namespace swh::author
