// swh's random draws: the generator is the standard's mt19937_64, the draws are swh's own, so a
// seed gives the same values (and the same sampled utterance) on any standard library.
#include "core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace swh {
namespace {

TEST(Random, TheGeneratorIsTheStandardsMersenneTwister) {
  // The C++ standard fixes mt19937_64's 10000th output for the default seed, 5489.
  Random random(5489);
  std::uint64_t value = 0;
  for (int i = 0; i < 10000; ++i) value = random.next();
  EXPECT_EQ(value, 9981545732273789042ull);
}

TEST(Random, ASeedGivesTheseDrawsOnEveryStandardLibrary) {
  // Pinned: a change here changes every sampled and random utterance of a seed.
  Random normal(1);
  EXPECT_DOUBLE_EQ(normal.normal(), -0.039399956754155314);
  EXPECT_DOUBLE_EQ(normal.normal(), -0.38683176162103955);
  EXPECT_DOUBLE_EQ(normal.normal(), -0.24894784633514516);
  Random below(1);
  std::vector<std::uint64_t> drawn;
  for (int i = 0; i < 5; ++i) drawn.push_back(below.below(10));
  EXPECT_EQ(drawn, (std::vector<std::uint64_t>{8, 2, 0, 6, 4}));
  EXPECT_EQ(Random::stream(1, 1).next(), 17453272488882314606ull);
}

TEST(Random, NormalDrawsHaveMeanZeroAndUnitVariance) {
  Random random(7);
  const int n = 200000;
  double sum = 0, squares = 0;
  int beyond_two = 0;
  for (int i = 0; i < n; ++i) {
    const double z = random.normal();
    sum += z;
    squares += z * z;
    beyond_two += std::abs(z) > 2;
  }
  EXPECT_NEAR(sum / n, 0, 0.01);
  EXPECT_NEAR(squares / n, 1, 0.01);
  EXPECT_NEAR(static_cast<double>(beyond_two) / n, 0.0455, 0.002);  // P(|Z| > 2)
}

TEST(Random, BelowIsUniformAndInRange) {
  Random random(11);
  const std::uint64_t n = 7;
  std::vector<int> counts(n);
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    const std::uint64_t v = random.below(n);
    ASSERT_LT(v, n);
    ++counts[v];
  }
  double chi_square = 0;
  for (int c : counts) chi_square += std::pow(c - draws / 7.0, 2) / (draws / 7.0);
  EXPECT_LT(chi_square, 22.5) << "6 degrees of freedom: p < 0.001 beyond";
  EXPECT_EQ(Random(3).below(1), 0u);
}

TEST(Random, StreamsOfOneSeedAreIndependentAndRepeatable) {
  std::set<std::uint64_t> firsts;
  for (std::uint64_t stream = 0; stream < 100; ++stream) {
    EXPECT_EQ(Random::stream(1, stream).next(), Random::stream(1, stream).next());
    firsts.insert(Random::stream(1, stream).next());
  }
  EXPECT_EQ(firsts.size(), 100u);
  EXPECT_NE(Random::stream(1, 2).next(), Random::stream(2, 1).next());
}

}  // namespace
}  // namespace swh
