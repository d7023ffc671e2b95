// Exact rational arithmetic: normalisation, parsing, rounding, overflow.
#include "core/rational.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "swh/error.hpp"

namespace swh {
namespace {

TEST(Rational, NormalisesSignAndCommonFactors) {
  EXPECT_EQ(Rational::of(60000, 2002), Rational::of(30000, 1001));
  EXPECT_EQ(Rational::of(3, -6), (Rational{-1, 2}));
  EXPECT_EQ(Rational::of(0, -7), (Rational{0, 1}));
  EXPECT_THROW(Rational::of(1, 0), Error);
}

struct ParseRow {
  const char* text;
  Rational expected;
  friend void PrintTo(const ParseRow& row, std::ostream* out) { *out << row.text; }
};

class RationalParse : public ::testing::TestWithParam<ParseRow> {};

TEST_P(RationalParse, ReadsExactly) {
  EXPECT_EQ(Rational::parse(GetParam().text), GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(Rows, RationalParse,
                         ::testing::Values(ParseRow{"48000", {48000, 1}},
                                           ParseRow{"30000/1001", {30000, 1001}},
                                           ParseRow{"29.97", {2997, 100}},
                                           ParseRow{"-2.5", {-5, 2}}, ParseRow{"-.5", {-1, 2}},
                                           ParseRow{"3599.9964", {8999991, 2500}},
                                           ParseRow{"4/6", {2, 3}}));

TEST(Rational, RefusesGarbage) {
  for (const char* text : {"", "abc", "1/0", "1.2.3", "1/", "/2", ".", "1e5", "1.-5", " 3"}) {
    EXPECT_THROW(Rational::parse(text), Error) << text;
  }
}

TEST(Rational, FloorCeilRoundOnBothSides) {
  EXPECT_EQ(floor(Rational::of(7, 2)), 3);
  EXPECT_EQ(ceil(Rational::of(7, 2)), 4);
  EXPECT_EQ(round(Rational::of(7, 2)), 4);
  EXPECT_EQ(floor(Rational::of(-7, 2)), -4);
  EXPECT_EQ(ceil(Rational::of(-7, 2)), -3);
  EXPECT_EQ(round(Rational::of(-7, 2)), -4);
  EXPECT_EQ(floor(Rational::of(-6, 2)), -3);
  EXPECT_EQ(round(Rational::of(30000, 1001)), 30);
  EXPECT_EQ(round(Rational::of(24000, 1001)), 24);
}

TEST(Rational, ArithmeticAndOrder) {
  Rational frame = Rational::of(1001, 30000);
  EXPECT_EQ(frame * Rational::of(107892), Rational::of(107999892, 30000));
  EXPECT_EQ(Rational::of(1, 3) + Rational::of(1, 6), Rational::of(1, 2));
  EXPECT_EQ(Rational::of(1, 3) - Rational::of(1, 2), Rational::of(-1, 6));
  EXPECT_EQ(Rational::of(3, 4) / Rational::of(3, 8), Rational::of(2));
  EXPECT_LT(Rational::of(29970, 1000), Rational::of(30000, 1001));
  EXPECT_THROW(Rational::of(1) / Rational::of(0), Error);
}

TEST(Rational, OverflowIsAnErrorNotAWrap) {
  Rational big = Rational::of(std::numeric_limits<std::int64_t>::max());
  EXPECT_THROW(big * Rational::of(2), Error);
  EXPECT_THROW(big + Rational::of(1), Error);
}

TEST(Rational, DecimalText) {
  EXPECT_EQ(to_decimal_string(Rational::of(107999892, 30000)), "3599.9964");
  EXPECT_EQ(to_decimal_string(Rational::of(1001, 30000)), "0.033366667");
  EXPECT_EQ(to_decimal_string(Rational::of(-1, 4)), "-0.25");
  EXPECT_EQ(to_decimal_string(Rational::of(5)), "5");
  EXPECT_EQ(to_decimal_string(Rational::of(2, 3), 2), "0.67");
  EXPECT_EQ(Rational::of(30000, 1001).to_string(), "30000/1001");
  EXPECT_EQ(Rational::of(25).to_string(), "25");
}

}  // namespace
}  // namespace swh
