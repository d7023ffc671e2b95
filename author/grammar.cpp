// Line-oriented parser and well-formedness checks of character grammars.
#include "author/grammar.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "core/file.hpp"
#include "core/text.hpp"
#include "core/text_encoding.hpp"

namespace swh::author {
namespace {

constexpr std::string_view kArrowAscii = "->";
constexpr std::string_view kArrowUnicode = "→";
constexpr std::string_view kClub = "♣";
constexpr std::string_view kEpsilon = "ε";

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}
bool is_pause(std::string_view token) {
  return token == "%" || token == kClub;
}
bool is_epsilon(std::string_view token) {
  return token == kEpsilon || token == "eps";
}
bool is_clause(std::string_view token) {
  return token.starts_with("IF:") || token.starts_with("AS:");
}

struct Token {
  std::string text;
  int column;  // 1-based, in characters
};

struct Clause {
  bool is_condition;  // IF: (else AS:)
  std::string text;   // after the marker
  int line;
  int marker_column;
  int text_column;
};

// A production as read, before its symbols are resolved.
struct RawProduction {
  Token lhs;
  std::vector<Token> rhs;
  std::optional<Clause> condition, functions;
  int line;
};

// Splits `text` (which starts at character column `column`) at white space.
std::vector<Token> split_tokens(std::string_view line, std::size_t begin, std::size_t end) {
  std::vector<Token> tokens;
  std::size_t pos = begin;
  while (pos < end) {
    while (pos < end && is_space(line[pos])) ++pos;
    std::size_t start = pos;
    while (pos < end && !is_space(line[pos])) ++pos;
    if (pos > start) {
      tokens.push_back(
          {std::string(line.substr(start, pos - start)), column_after(line.substr(0, start))});
    }
  }
  return tokens;
}

// The byte offset where a '#' comment starts (outside double quotes), or the line's size.
std::size_t comment_start(std::string_view line) {
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;
    if (line[i] == '#' && !quoted) return i;
  }
  return line.size();
}

// Byte offsets of IF:/AS: markers that start a token outside quotes, from `begin`.
std::vector<std::size_t> clause_markers(std::string_view line, std::size_t begin) {
  std::vector<std::size_t> markers;
  bool quoted = false;
  for (std::size_t i = begin; i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;
    if (quoted || (i > begin && !is_space(line[i - 1]))) continue;
    if (is_clause(line.substr(i, 3))) markers.push_back(i);
  }
  return markers;
}

std::size_t find_arrow(std::string_view line, std::size_t* arrow_size) {
  std::size_t ascii = line.find(kArrowAscii);
  std::size_t unicode = line.find(kArrowUnicode);
  if (unicode < ascii) {
    *arrow_size = kArrowUnicode.size();
    return unicode;
  }
  *arrow_size = kArrowAscii.size();
  return ascii;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

class GrammarReader {
 public:
  GrammarReader(std::string_view text, std::string source) : text_(text_as_utf8(text)) {
    grammar_.source = std::move(source);
    if (const std::optional<std::size_t> non_utf8 = first_non_utf8_byte(text)) {
      // Everything before the first such byte is UTF-8, and the same in the decoded text.
      const std::string_view before = text.substr(0, *non_utf8);
      const std::size_t line_start = before.rfind('\n') + 1;  // npos + 1 == 0
      warning(static_cast<int>(std::count(before.begin(), before.end(), '\n')) + 1,
              column_after(before.substr(line_start)),
              "the grammar is not UTF-8 (byte " + std::to_string(*non_utf8) +
                  " is not): it was read as Windows-1252",
              "save it as UTF-8 if its words look wrong");
    }
  }

  GrammarCheck run() {
    read_lines();
    if (raw_.empty() && !has_errors()) {
      error(1, 1, "the grammar has no productions", "write at least one, e.g. 'Start -> hello'");
    }
    if (!raw_.empty()) {
      resolve();
      inherit_functions();
      check_structure();
    }
    std::stable_sort(check_.diagnostics.begin(), check_.diagnostics.end(),
                     [](const Diagnostic& a, const Diagnostic& b) {
                       return a.where.line.value_or(0) < b.where.line.value_or(0);
                     });
    if (!has_errors()) check_.grammar = std::move(grammar_);
    return std::move(check_);
  }

 private:
  bool has_errors() const { return check_.count(Diagnostic::Severity::error) > 0; }

  void report(Diagnostic::Severity severity, int line, int column, std::string message,
              std::string hint) {
    Diagnostic d;
    d.severity = severity;
    d.where.source = grammar_.source;
    d.where.line = line;
    d.where.column = column;
    d.message = std::move(message);
    d.hint = std::move(hint);
    check_.diagnostics.push_back(std::move(d));
  }
  void error(int line, int column, std::string message, std::string hint) {
    report(Diagnostic::Severity::error, line, column, std::move(message), std::move(hint));
  }
  void warning(int line, int column, std::string message, std::string hint) {
    report(Diagnostic::Severity::warning, line, column, std::move(message), std::move(hint));
  }

  void read_lines() {
    std::string_view rest = text_;
    if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);  // UTF-8 byte-order mark
    int number = 0;
    while (!rest.empty() || number == 0) {
      std::size_t newline = rest.find('\n');
      std::string_view line = rest.substr(0, newline);
      rest = newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
      ++number;
      read_line(line.substr(0, comment_start(line)), number);
      if (newline == std::string_view::npos) break;
    }
  }

  void read_line(std::string_view line, int number) {
    std::size_t first = 0;
    while (first < line.size() && is_space(line[first])) ++first;
    if (first == line.size()) return;

    std::size_t arrow_size = 0;
    std::size_t arrow = find_arrow(line, &arrow_size);
    std::vector<std::size_t> markers = clause_markers(line, first);
    if (arrow == std::string_view::npos || (!markers.empty() && markers.front() < arrow)) {
      if (markers.empty() || markers.front() != first) {
        error(number, column_after(line.substr(0, first)),
              "expected a production 'Name -> words' or an IF:/AS: clause",
              "write e.g. 'Frame -> on that run %', with clauses on indented lines below it");
        return;
      }
      if (raw_.empty()) {
        error(number, column_after(line.substr(0, first)),
              std::string(line.substr(first, 3)) + " clause with no production before it",
              "put it after its production, on the same line or indented below it");
        return;
      }
      read_clauses(line, markers, number, raw_.back());
      return;
    }

    RawProduction production;
    production.line = number;
    std::vector<Token> lhs = split_tokens(line, first, arrow);
    int arrow_column = column_after(line.substr(0, arrow));
    if (lhs.empty()) {
      error(number, arrow_column, "the production has no left-hand side",
            "write the nonterminal it defines before the arrow, e.g. 'Frame -> ...'");
      return;
    }
    if (lhs.size() > 1) {
      error(number, lhs[1].column,
            "the left-hand side must be one nonterminal, not '" +
                std::string(line.substr(first, arrow - first)) + "'",
            "join the name into one word, e.g. " + lhs[0].text + lhs[1].text);
      return;
    }
    const std::string& name = lhs[0].text;
    if (is_pause(name) || is_epsilon(name) || is_clause(name)) {
      error(number, lhs[0].column, "'" + name + "' cannot be defined",
            "the left-hand side names a nonterminal such as 'Frame'");
      return;
    }
    production.lhs = lhs[0];
    std::size_t rhs_begin = arrow + arrow_size;
    std::vector<std::size_t> rhs_markers = clause_markers(line, rhs_begin);
    std::size_t rhs_end = rhs_markers.empty() ? line.size() : rhs_markers.front();
    production.rhs = split_tokens(line, rhs_begin, rhs_end);
    raw_.push_back(std::move(production));
    if (!rhs_markers.empty()) read_clauses(line, rhs_markers, number, raw_.back());
  }

  void read_clauses(std::string_view line, const std::vector<std::size_t>& markers, int number,
                    RawProduction& production) {
    for (std::size_t i = 0; i < markers.size(); ++i) {
      std::size_t begin = markers[i] + 3;
      std::size_t end = i + 1 < markers.size() ? markers[i + 1] : line.size();
      while (begin < end && is_space(line[begin])) ++begin;
      std::size_t trimmed_end = end;
      while (trimmed_end > begin && is_space(line[trimmed_end - 1])) --trimmed_end;
      Clause clause{
          line.substr(markers[i], 3) == "IF:", std::string(line.substr(begin, trimmed_end - begin)),
          number, column_after(line.substr(0, markers[i])), column_after(line.substr(0, begin))};
      std::optional<Clause>& slot =
          clause.is_condition ? production.condition : production.functions;
      if (slot) {
        error(number, clause.marker_column,
              std::string("a second ") + (clause.is_condition ? "IF:" : "AS:") +
                  " clause for the production on line " + std::to_string(production.line),
              clause.is_condition ? "join the conditions with 'and' in one IF:"
                                  : "list every function in one AS:, separated by commas");
        continue;
      }
      slot = std::move(clause);
    }
  }

  int nonterminal_index(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() ? -1 : it->second;
  }

  void resolve() {
    for (const RawProduction& raw : raw_) {
      if (index_.emplace(raw.lhs.text, static_cast<int>(grammar_.nonterminals.size())).second) {
        grammar_.nonterminals.push_back(raw.lhs.text);
      }
    }
    grammar_.alternatives.resize(grammar_.nonterminals.size());
    int start = nonterminal_index("Start");
    grammar_.start = start >= 0 ? start : 0;

    std::set<std::string> near_miss_reported;
    for (const RawProduction& raw : raw_) {
      Production p;
      p.lhs = nonterminal_index(raw.lhs.text);
      p.line = raw.line;
      p.column = raw.lhs.column;
      for (const Token& token : raw.rhs) {
        if (is_epsilon(token.text)) {
          if (raw.rhs.size() > 1) {
            error(raw.line, token.column,
                  "'" + token.text + "' is the empty string and must be the whole right-hand side",
                  "remove it, or write the production as '" + raw.lhs.text + " -> " + token.text +
                      "' alone");
          }
          continue;
        }
        Symbol symbol;
        symbol.text = token.text;
        symbol.line = raw.line;
        symbol.column = token.column;
        symbol.nonterminal = nonterminal_index(token.text);
        symbol.kind = is_pause(token.text)      ? Symbol::Kind::pause
                      : symbol.nonterminal >= 0 ? Symbol::Kind::nonterminal
                                                : Symbol::Kind::word;
        if (symbol.kind == Symbol::Kind::word && !near_miss_reported.contains(token.text)) {
          if (std::string near = near_miss(token.text); !near.empty()) {
            near_miss_reported.insert(token.text);
            warning(raw.line, token.column,
                    "'" + token.text + "' is read as a word, but it looks like the nonterminal '" +
                        near + "'",
                    "if you meant the nonterminal, write " + near);
          }
        }
        p.rhs.push_back(std::move(symbol));
      }
      if (raw.condition) {
        if (raw.condition->text.empty()) {
          error(raw.condition->line, raw.condition->marker_column, "IF: needs a condition",
                "write e.g. IF: type(cxt) = action-error");
        } else {
          ErrorPosition where;
          where.source = grammar_.source;
          where.line = raw.condition->line;
          where.column = raw.condition->text_column;
          try {
            p.condition = Condition::parse(raw.condition->text, where);
          } catch (const Error& e) {
            error(raw.condition->line, e.where().column.value_or(raw.condition->text_column),
                  e.message(), e.hint());
          }
        }
      }
      if (raw.functions) read_functions(*raw.functions, p);
      grammar_.alternatives[static_cast<std::size_t>(p.lhs)].push_back(
          static_cast<int>(grammar_.productions.size()));
      grammar_.productions.push_back(std::move(p));
    }
  }

  // A capitalised word close to a nonterminal's name is probably a misspelt reference.
  std::string near_miss(const std::string& word) const {
    if (word.size() < 4 || word[0] < 'A' || word[0] > 'Z') return {};
    for (const std::string& name : grammar_.nonterminals) {
      std::size_t limit = name.size() < 8 ? 1 : 2;
      if (edit_distance(word, name) <= limit) return name;
    }
    return {};
  }

  void read_functions(const Clause& clause, Production& p) {
    int line = clause.line;
    std::set<std::string> labels;
    std::size_t pos = 0;
    const std::string& text = clause.text;
    if (text.empty()) {
      error(line, clause.marker_column, "AS: needs at least one function name",
            "write e.g. AS: correct-error, reminder");
      return;
    }
    while (pos <= text.size()) {
      std::size_t comma = std::min(text.find(',', pos), text.size());
      std::string label = text.substr(pos, comma - pos);
      std::size_t b = label.find_first_not_of(" \t"), e = label.find_last_not_of(" \t");
      int column = clause.text_column + column_after(std::string_view(text).substr(0, pos)) - 1;
      if (b == std::string::npos) {
        error(line, column, "an empty function name in AS:", "remove the extra comma");
      } else {
        label = label.substr(b, e - b + 1);
        if (label.find_first_of(" \t") != std::string::npos) {
          error(line, column, "function '" + label + "' has a space in it",
                "functions are single names separated by commas, e.g. AS: correct-error, reminder");
        } else {
          labels.insert(label);
        }
      }
      pos = comma + 1;
    }
    p.functions.assign(labels.begin(), labels.end());
    // `p` is appended to the productions next, so its index is the current size.
    declared_functions_.insert(static_cast<int>(grammar_.productions.size()));
  }

  // grammar.md: a production without AS: takes the function of its sibling alternatives when
  // those declare exactly one function set; empty productions carry no function.
  void inherit_functions() {
    for (const std::vector<int>& alternatives : grammar_.alternatives) {
      std::set<std::vector<std::string>> declared;
      for (int id : alternatives) {
        const Production& p = grammar_.productions[static_cast<std::size_t>(id)];
        if (declared_functions_.contains(id) && !p.empty()) declared.insert(p.functions);
      }
      for (int id : alternatives) {
        Production& p = grammar_.productions[static_cast<std::size_t>(id)];
        if (p.empty() && declared_functions_.contains(id)) {
          warning(p.line, p.column,
                  "AS: on an empty production is ignored: empty productions carry no function",
                  "remove the AS: clause");
          p.functions.clear();
        } else if (!declared_functions_.contains(id) && !p.empty() && declared.size() == 1) {
          p.functions = *declared.begin();
          p.functions_inherited = true;
        }
      }
    }
  }

  // Where nonterminal `from` first uses `to`, for messages.
  const Symbol* first_use(int from, int to) const {
    for (int id : grammar_.alternatives[static_cast<std::size_t>(from)]) {
      for (const Symbol& s : grammar_.productions[static_cast<std::size_t>(id)].rhs) {
        if (s.nonterminal == to) return &s;
      }
    }
    return nullptr;
  }

  void check_structure() {
    std::size_t n = grammar_.nonterminals.size();
    std::vector<std::set<int>> uses(n);
    for (const Production& p : grammar_.productions) {
      for (const Symbol& s : p.rhs) {
        if (s.kind == Symbol::Kind::nonterminal)
          uses[static_cast<std::size_t>(p.lhs)].insert(s.nonterminal);
      }
    }
    check_recursion(uses);
    check_productive();
    check_reachable(uses);
    check_duplicates();
  }

  void check_recursion(const std::vector<std::set<int>>& uses) {
    std::size_t n = uses.size();
    enum Color { white, gray, black };
    std::vector<Color> color(n, white);
    std::vector<int> stack;
    std::set<std::set<int>> reported;
    std::vector<std::pair<int, std::set<int>::const_iterator>> frames;
    for (std::size_t root = 0; root < n; ++root) {
      if (color[root] != white) continue;
      frames.push_back({static_cast<int>(root), uses[root].begin()});
      color[root] = gray;
      stack.push_back(static_cast<int>(root));
      while (!frames.empty()) {
        auto& [node, it] = frames.back();
        if (it == uses[static_cast<std::size_t>(node)].end()) {
          color[static_cast<std::size_t>(node)] = black;
          stack.pop_back();
          frames.pop_back();
          continue;
        }
        int next = *it++;
        if (color[static_cast<std::size_t>(next)] == gray) {
          auto begin = std::find(stack.begin(), stack.end(), next);
          std::set<int> members(begin, stack.end());
          if (!reported.insert(members).second) continue;
          std::string cycle;
          for (auto member = begin; member != stack.end(); ++member) {
            cycle += grammar_.nonterminals[static_cast<std::size_t>(*member)] + " -> ";
          }
          cycle += grammar_.nonterminals[static_cast<std::size_t>(next)];
          const Symbol* use = first_use(node, next);
          error(use ? use->line : 1, use ? use->column : 1,
                "recursion: " + cycle +
                    " (a grammar may not derive a string containing the "
                    "nonterminal it started from)",
                "break the cycle, e.g. by spelling out the repeated part as its own nonterminal");
        } else if (color[static_cast<std::size_t>(next)] == white) {
          color[static_cast<std::size_t>(next)] = gray;
          stack.push_back(next);
          frames.push_back({next, uses[static_cast<std::size_t>(next)].begin()});
        }
      }
    }
  }

  void check_productive() {
    std::size_t n = grammar_.nonterminals.size();
    std::vector<bool> productive(n, false);
    for (bool changed = true; changed;) {
      changed = false;
      for (const Production& p : grammar_.productions) {
        if (productive[static_cast<std::size_t>(p.lhs)]) continue;
        bool all = std::all_of(p.rhs.begin(), p.rhs.end(), [&](const Symbol& s) {
          return s.kind != Symbol::Kind::nonterminal ||
                 productive[static_cast<std::size_t>(s.nonterminal)];
        });
        if (all) productive[static_cast<std::size_t>(p.lhs)] = changed = true;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (productive[i]) continue;
      const Production& first =
          grammar_.productions[static_cast<std::size_t>(grammar_.alternatives[i].front())];
      error(first.line, first.column,
            "'" + grammar_.nonterminals[i] +
                "' derives no finite string: every alternative "
                "leads into a recursion",
            "give it an alternative made of words only, or remove the recursion");
    }
  }

  void check_reachable(const std::vector<std::set<int>>& uses) {
    std::vector<bool> reached(grammar_.nonterminals.size(), false);
    std::vector<int> todo{grammar_.start};
    reached[static_cast<std::size_t>(grammar_.start)] = true;
    while (!todo.empty()) {
      int node = todo.back();
      todo.pop_back();
      for (int next : uses[static_cast<std::size_t>(node)]) {
        if (!reached[static_cast<std::size_t>(next)]) {
          reached[static_cast<std::size_t>(next)] = true;
          todo.push_back(next);
        }
      }
    }
    for (std::size_t i = 0; i < reached.size(); ++i) {
      if (reached[i]) continue;
      const Production& first =
          grammar_.productions[static_cast<std::size_t>(grammar_.alternatives[i].front())];
      warning(first.line, first.column,
              "'" + grammar_.nonterminals[i] + "' is never used from the start symbol '" +
                  grammar_.nonterminals[static_cast<std::size_t>(grammar_.start)] + "'",
              "use it in a production, or remove it");
    }
  }

  void check_duplicates() {
    std::map<std::string, int> seen;
    for (std::size_t i = 0; i < grammar_.productions.size(); ++i) {
      const Production& p = grammar_.productions[i];
      std::string key = grammar_.production_text(static_cast<int>(i)) +
                        " IF: " + (p.condition ? p.condition->to_string() : "");
      auto [it, fresh] = seen.emplace(key, p.line);
      if (!fresh) {
        warning(p.line, p.column, "repeats the production on line " + std::to_string(it->second),
                "remove one of them");
      }
    }
  }

  std::string text_;
  Grammar grammar_;
  GrammarCheck check_;
  std::vector<RawProduction> raw_;
  std::map<std::string, int> index_;
  std::set<int> declared_functions_;
};

}  // namespace

std::string Grammar::production_text(int production) const {
  const Production& p = productions[static_cast<std::size_t>(production)];
  std::string text = nonterminals[static_cast<std::size_t>(p.lhs)] + " ->";
  if (p.rhs.empty()) return text + " ε";
  for (const Symbol& s : p.rhs) text += " " + s.text;
  return text;
}

std::string Diagnostic::to_string() const {
  std::string text = where.source;
  if (where.line) text += ":" + std::to_string(*where.line);
  if (where.column) text += ":" + std::to_string(*where.column);
  text += severity == Severity::error ? ": error: " : ": warning: ";
  text += message;
  if (!hint.empty()) text += " (" + hint + ")";
  return text;
}

std::size_t GrammarCheck::count(Diagnostic::Severity severity) const {
  return static_cast<std::size_t>(
      std::count_if(diagnostics.begin(), diagnostics.end(),
                    [severity](const Diagnostic& d) { return d.severity == severity; }));
}

GrammarCheck check_grammar(std::string_view text, std::string source) {
  return GrammarReader(text, std::move(source)).run();
}

Grammar GrammarCheck::grammar_or_throw() && {
  if (ok()) return std::move(*grammar);
  std::size_t errors = count(Diagnostic::Severity::error);
  for (const Diagnostic& d : diagnostics) {
    if (d.severity != Diagnostic::Severity::error) continue;
    std::string message = d.message;
    if (errors > 1) message += " (and " + std::to_string(errors - 1) + " more error(s))";
    throw Error(Errc::parse_error, message, d.where, d.hint);
  }
  throw Error(Errc::parse_error, "the grammar is not well-formed");
}

Grammar parse_grammar(std::string_view text, std::string source) {
  return check_grammar(text, std::move(source)).grammar_or_throw();
}

Grammar load_grammar(const std::string& path) {
  return parse_grammar(read_file(path), path);
}

}  // namespace swh::author
