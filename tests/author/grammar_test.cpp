// Grammar parsing and well-formedness: the tutor example, inheritance of functions, and every
// error and warning with its line, column and advice.
#include "author/grammar.hpp"

#include <gtest/gtest.h>

#include "core/file.hpp"

namespace swh::author {
namespace {

const std::string kTutor = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";

TEST(Grammar, ReadsTheTutorExample) {
  Grammar g = load_grammar(kTutor);
  EXPECT_EQ(g.productions.size(), 12u);
  EXPECT_EQ(g.nonterminals.size(), 8u);
  EXPECT_EQ(g.nonterminals[static_cast<std::size_t>(g.start)], "Start");
  const Production& frame = g.productions[1];
  EXPECT_EQ(g.production_text(1), "Frame -> on that run %");
  EXPECT_EQ(frame.rhs.size(), 4u);
  EXPECT_EQ(frame.rhs[3].kind, Symbol::Kind::pause);
  ASSERT_TRUE(frame.condition.has_value());
  EXPECT_EQ(frame.condition->to_string(), "contrastive(cxt)");
  EXPECT_EQ(frame.functions, std::vector<std::string>{"contrast"});
  EXPECT_EQ(frame.line, 4);
  EXPECT_TRUE(g.productions[2].empty());
  EXPECT_EQ(g.production_text(2), "Frame -> ε");
  EXPECT_TRUE(g.productions[2].functions.empty()) << "empty productions carry no function";
}

TEST(Grammar, StartIsTheFirstLhsWithoutAStartSymbol) {
  Grammar g = parse_grammar("Greeting -> hello Name\nName -> Ana\nName -> Bo\n", "g");
  EXPECT_EQ(g.nonterminals[static_cast<std::size_t>(g.start)], "Greeting");
  EXPECT_EQ(g.productions[0].rhs[1].kind, Symbol::Kind::nonterminal);
}

TEST(Grammar, AlternativesInheritTheirSiblingsFunction) {
  Grammar g = parse_grammar(
      "Start -> Action\n"
      "Action -> to grab the board %\n  AS: correct-action\n"
      "Action -> to jump off %\n"
      "Action -> ε\n"
      "Mixed -> a  AS: one\nMixed -> b  AS: two\nMixed -> c\nStart -> Mixed\n",
      "g");
  EXPECT_EQ(g.productions[2].functions, std::vector<std::string>{"correct-action"});
  EXPECT_TRUE(g.productions[2].functions_inherited);
  EXPECT_TRUE(g.productions[3].functions.empty()) << "ε takes no function";
  EXPECT_TRUE(g.productions[6].functions.empty()) << "siblings declare two different sets";
}

TEST(Grammar, SpellingsOfArrowsBreaksAndEpsilon) {
  Grammar g = parse_grammar(
      "\xEF\xBB\xBFStart → Hi ♣ there # a comment\nHi -> eps\nHi -> hi   IF: x(cxt) = \"#1\"   AS: "
      "greet, open\n",
      "g");
  EXPECT_EQ(g.productions[0].rhs.size(), 3u);
  EXPECT_EQ(g.productions[0].rhs[1].kind, Symbol::Kind::pause);
  EXPECT_EQ(g.productions[0].rhs[1].column, 12);
  EXPECT_TRUE(g.productions[1].empty());
  EXPECT_EQ(g.productions[2].condition->to_string(), "x(cxt) = \"#1\"") << "# inside quotes";
  EXPECT_EQ(g.productions[2].functions, (std::vector<std::string>{"greet", "open"}));
}

TEST(Grammar, WordsKeepCaseAndPunctuation) {
  Grammar g = parse_grammar("Start -> Ow, dude! You 50%\n", "g");
  std::vector<std::string> words;
  for (const Symbol& s : g.productions[0].rhs) words.push_back(s.text);
  EXPECT_EQ(words, (std::vector<std::string>{"Ow,", "dude!", "You", "50%"}));
  EXPECT_EQ(g.productions[0].rhs[3].kind, Symbol::Kind::word) << "only a lone % is a break";
}

struct DiagnosticRow {
  const char* name;
  const char* text;
  Diagnostic::Severity severity;
  int line, column;
  const char* says;
  friend void PrintTo(const DiagnosticRow& row, std::ostream* out) { *out << row.name; }
};

class GrammarDiagnostics : public ::testing::TestWithParam<DiagnosticRow> {};

TEST_P(GrammarDiagnostics, NameTheLineColumnAndRemedy) {
  const DiagnosticRow& row = GetParam();
  GrammarCheck check = check_grammar(row.text, "bad.grammar");
  const Diagnostic* found = nullptr;
  for (const Diagnostic& d : check.diagnostics) {
    if (d.message.find(row.says) != std::string::npos) found = &d;
  }
  ASSERT_NE(found, nullptr) << row.name << ": no diagnostic says '" << row.says << "'";
  EXPECT_EQ(found->severity, row.severity) << found->to_string();
  EXPECT_EQ(found->where.source, "bad.grammar");
  EXPECT_EQ(found->where.line, row.line) << found->to_string();
  EXPECT_EQ(found->where.column, row.column) << found->to_string();
  EXPECT_FALSE(found->hint.empty()) << found->to_string();
  EXPECT_EQ(check.ok(), row.severity == Diagnostic::Severity::warning) << found->to_string();
}

using S = Diagnostic::Severity;
INSTANTIATE_TEST_SUITE_P(
    Rows, GrammarDiagnostics,
    ::testing::Values(
        DiagnosticRow{"recursion", "Start -> A\nA -> b C\nC -> A d\n", S::error, 3, 6,
                      "recursion: A -> C -> A"},
        DiagnosticRow{"self", "Start -> x Start\nStart -> y\n", S::error, 1, 12,
                      "recursion: Start -> Start"},
        DiagnosticRow{"unproductive", "Start -> A\nA -> B\nB -> A\n", S::error, 1, 1,
                      "'Start' derives no finite string"},
        DiagnosticRow{"unreachable", "Start -> hi\nOrphan -> lost\n", S::warning, 2, 1,
                      "'Orphan' is never used"},
        DiagnosticRow{"near miss", "Start -> Greting there\nGreeting -> hi\n", S::warning, 1, 10,
                      "looks like the nonterminal 'Greeting'"},
        DiagnosticRow{"no arrow", "Start -> hi\nthis is prose\n", S::error, 2, 1,
                      "expected a production"},
        DiagnosticRow{"clause first", "  IF: a(cxt)\nStart -> hi\n", S::error, 1, 3,
                      "clause with no production before it"},
        DiagnosticRow{"two lhs", "Big Start -> hi\n", S::error, 1, 5, "must be one nonterminal"},
        DiagnosticRow{"no lhs", "-> hi\n", S::error, 1, 1, "no left-hand side"},
        DiagnosticRow{"epsilon mixed", "Start -> hi ε there\n", S::error, 1, 13,
                      "must be the whole right-hand side"},
        DiagnosticRow{"second if", "Start -> hi\n  IF: a(cxt)\n  IF: b(cxt)\n", S::error, 3, 3,
                      "a second IF: clause"},
        DiagnosticRow{"second as", "Start -> hi  AS: x\n  AS: y\n", S::error, 2, 3,
                      "a second AS: clause"},
        DiagnosticRow{"empty if", "Start -> hi IF:\n", S::error, 1, 13, "IF: needs a condition"},
        DiagnosticRow{"bad condition", "Start -> hi\n    IF: type(cxt) = late or\n", S::error, 2,
                      28, "needs a condition after it"},
        DiagnosticRow{"empty as", "Start -> hi\n  AS:\n", S::error, 2, 3, "AS: needs at least"},
        DiagnosticRow{"spaced function", "Start -> hi  AS: correct error\n", S::error, 1, 18,
                      "has a space in it"},
        DiagnosticRow{"empty function", "Start -> hi  AS: a,,b\n", S::error, 1, 20,
                      "an empty function name"},
        DiagnosticRow{"as on epsilon", "Start -> A b\nA -> ε\n  AS: skip\n", S::warning, 2, 1,
                      "AS: on an empty production is ignored"},
        DiagnosticRow{"duplicate", "Start -> hi\nStart -> hi\n", S::warning, 2, 1,
                      "repeats the production on line 1"},
        DiagnosticRow{"empty grammar", "# nothing but a comment\n\n", S::error, 1, 1,
                      "has no productions"},
        DiagnosticRow{"undefinable", "% -> hi\n", S::error, 1, 1, "cannot be defined"}),
    [](const ::testing::TestParamInfo<DiagnosticRow>& row) {
      std::string name = row.param.name;
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

TEST(Grammar, ChecksCollectEveryProblem) {
  GrammarCheck check = check_grammar("Start -> A\nA -> A\n  IF: (x(cxt)\nB -> b\n", "g");
  EXPECT_FALSE(check.ok());
  EXPECT_GE(check.count(Diagnostic::Severity::error), 2u);
  EXPECT_EQ(check.count(Diagnostic::Severity::warning), 1u);
  try {
    parse_grammar("Start -> A\nA -> A\n  IF: (x(cxt)\n", "g");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more error"), std::string::npos) << e.what();
  }
}

TEST(Grammar, MissingFileIsNotFound) {
  try {
    load_grammar("/nonexistent/x.grammar");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
    EXPECT_EQ(e.where().source, "/nonexistent/x.grammar");
  }
}

}  // namespace
}  // namespace swh::author
