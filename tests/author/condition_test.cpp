// IF: conditions: parsing, canonical text, evaluation, and errors with columns.
#include "author/condition.hpp"

#include <gtest/gtest.h>

namespace swh::author {
namespace {

ErrorPosition at_column(int column) {
  ErrorPosition where;
  where.source = "g.grammar";
  where.line = 7;
  where.column = column;
  return where;
}

struct EvalRow {
  const char* condition;
  bool expected;
  friend void PrintTo(const EvalRow& row, std::ostream* out) { *out << row.condition; }
};

class ConditionEvaluates : public ::testing::TestWithParam<EvalRow> {};

TEST_P(ConditionEvaluates, AgainstTheTutorContext) {
  Context cxt = Context::parse(R"({"contrastive": true, "type": "action-error",
    "error-type": "early", "info": "early-grab", "prev-info": "early-grab", "tries": 2,
    "name": "two words"})");
  Condition c = Condition::parse(GetParam().condition, at_column(5));
  EXPECT_EQ(c.evaluate(cxt), GetParam().expected) << GetParam().condition;
  // The canonical text reads back to a condition with the same value and the same text.
  Condition again = Condition::parse(c.to_string(), at_column(1));
  EXPECT_EQ(again.evaluate(cxt), GetParam().expected) << c.to_string();
  EXPECT_EQ(again.to_string(), c.to_string());
}

INSTANTIATE_TEST_SUITE_P(
    Rows, ConditionEvaluates,
    ::testing::Values(
        EvalRow{"contrastive(cxt)", true}, EvalRow{"missing(cxt)", false},
        EvalRow{"type(cxt) = action-error", true}, EvalRow{"action-error = type(cxt)", true},
        EvalRow{"type(cxt) != action-error", false}, EvalRow{"missing(cxt) = x", false},
        EvalRow{"missing(cxt) != x", true}, EvalRow{"info(cxt) = prev-info(cxt)", true},
        EvalRow{"info(cxt) = error-type(cxt)", false}, EvalRow{"info(cxt) = missing(cxt)", false},
        EvalRow{"tries(cxt) = 2", true}, EvalRow{"tries(cxt) = 2.0", true},
        EvalRow{"name(cxt) = \"two words\"", true}, EvalRow{"not contrastive(cxt)", false},
        EvalRow{"not not contrastive(cxt)", true},
        EvalRow{"contrastive(cxt) and error-type(cxt) = late", false},
        EvalRow{"contrastive(cxt) or error-type(cxt) = late", true},
        EvalRow{"error-type(cxt) = late or error-type(cxt) = early and tries(cxt) = 2", true},
        EvalRow{"(error-type(cxt) = late or error-type(cxt) = early) and tries(cxt) = 3", false},
        EvalRow{"not (contrastive(cxt) and missing(cxt))", true},
        EvalRow{"  type(cxt)  =  action-error  ", true}));

TEST(Condition, CanonicalTextUsesFewestParentheses) {
  EXPECT_EQ(Condition::parse("a(cxt)=b  and ((c(cxt)))", at_column(1)).to_string(),
            "a(cxt) = b and c(cxt)");
  EXPECT_EQ(Condition::parse("(a(cxt) or b(cxt)) and c(cxt)", at_column(1)).to_string(),
            "(a(cxt) or b(cxt)) and c(cxt)");
  EXPECT_EQ(Condition::parse("not (a(cxt) or b(cxt))", at_column(1)).to_string(),
            "not (a(cxt) or b(cxt))");
  EXPECT_EQ(Condition::parse("x(cxt) = \"and\"", at_column(1)).to_string(), "x(cxt) = \"and\"");
  EXPECT_EQ(Condition::parse("x(cxt) = \"a\\\"b\"", at_column(1)).to_string(),
            "x(cxt) = \"a\\\"b\"");
}

TEST(Condition, ListsItsFeatures) {
  Condition c =
      Condition::parse("info(cxt) = prev-info(cxt) and not info(cxt) or z(cxt)", at_column(1));
  EXPECT_EQ(c.features(), (std::vector<std::string>{"info", "prev-info", "z"}));
}

struct BadRow {
  const char* condition;
  const char* says;
  int column;  // absolute, with the clause text starting at column 10
  friend void PrintTo(const BadRow& row, std::ostream* out) { *out << row.condition; }
};

class ConditionRefuses : public ::testing::TestWithParam<BadRow> {};

TEST_P(ConditionRefuses, NamingTheColumnAndWhatToWrite) {
  try {
    Condition c = Condition::parse(GetParam().condition, at_column(10));
    ADD_FAILURE() << GetParam().condition << " was read as " << c.to_string();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_NE(e.message().find(GetParam().says), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, 7);
    EXPECT_EQ(e.where().source, "g.grammar");
    EXPECT_EQ(e.where().column, GetParam().column) << e.what();
    EXPECT_FALSE(e.hint().empty()) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rows, ConditionRefuses,
    ::testing::Values(
        BadRow{"", "needs a condition", 10}, BadRow{"late", "alone is not a condition", 10},
        BadRow{"type(ctx) = late", "read from the context as type(cxt)", 15},
        BadRow{"type(cxt = late", "never closed", 14},
        BadRow{"(a(cxt) and b(cxt)", "never closed", 10},
        BadRow{"a(cxt))", "has no '(' to close", 16},
        BadRow{"a(cxt) b(cxt)", "after a complete condition", 17},
        BadRow{"a(cxt) and", "needs a condition after it", 20},
        BadRow{"not", "needs a condition after it", 13},
        BadRow{"a(cxt) =", "needs a right-hand side", 18},
        BadRow{"x = y", "compares two literals", 14}, BadRow{"a(cxt) = and", "is a keyword", 19},
        BadRow{"a(cxt) = \"open", "never closed", 19}, BadRow{"= a(cxt)", "not '='", 10},
        BadRow{"naïve(cxt) = é and", "needs a condition after it", 28}));

}  // namespace
}  // namespace swh::author
