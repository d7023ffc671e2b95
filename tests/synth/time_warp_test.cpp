// Piecewise-linear time warps between motion and speech landmarks.
#include "synth/time_warp.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "swh/error.hpp"

namespace swh::synth {
namespace {

TEST(TimeWarp, MapsLandmarksAndInterpolatesBetween) {
  TimeWarp warp = TimeWarp::through({0.0, 0.4, 1.0}, {0.0, 0.5, 1.0});
  EXPECT_DOUBLE_EQ(warp.to_target(0.4), 0.5);
  EXPECT_DOUBLE_EQ(warp.to_target(0.2), 0.25);
  EXPECT_DOUBLE_EQ(warp.to_target(0.7), 0.75);
  EXPECT_DOUBLE_EQ(warp.to_source(0.75), 0.7);
  for (double t = -0.5; t < 1.5; t += 0.01) {
    EXPECT_NEAR(warp.to_source(warp.to_target(t)), t, 1e-12) << t;
  }
}

TEST(TimeWarp, ExtendsEndSegmentsOutside) {
  TimeWarp warp = TimeWarp::through({1.0, 2.0}, {0.0, 2.0});
  EXPECT_DOUBLE_EQ(warp.to_target(0.0), -2.0);
  EXPECT_DOUBLE_EQ(warp.to_target(3.0), 4.0);
}

TEST(TimeWarp, LogRatesAreTheDeliveryTerms) {
  TimeWarp warp = TimeWarp::through({0.0, 0.4, 1.0}, {0.0, 0.5, 1.0});
  std::vector<double> rates = warp.log_rates();
  ASSERT_EQ(rates.size(), 2u);
  EXPECT_NEAR(rates[0], std::log(0.5 / 0.4), 1e-12);
  EXPECT_NEAR(rates[1], std::log(0.5 / 0.6), 1e-12);
  TimeWarp identity = TimeWarp::through({0, 1, 2}, {5, 6, 7});
  for (double r : identity.log_rates()) EXPECT_DOUBLE_EQ(r, 0.0);
}

TEST(TimeWarp, RefusesNonMonotoneOrMismatchedLandmarks) {
  EXPECT_THROW(TimeWarp::through({0.0}, {0.0}), Error);
  EXPECT_THROW(TimeWarp::through({0.0, 1.0}, {0.0, 1.0, 2.0}), Error);
  EXPECT_THROW(TimeWarp::through({0.0, 1.0, 1.0}, {0.0, 1.0, 2.0}), Error);
  EXPECT_THROW(TimeWarp::through({0.0, 1.0}, {1.0, 0.5}), Error);
  EXPECT_THROW(TimeWarp::through({0.0, NAN}, {0.0, 1.0}), Error);
}

TEST(TimeWarp, PhraseWarpKeepsTheLandmarksBothSidesHave) {
  // The clip has two peaks, the speech one: the second pair is dropped, the ends kept.
  const TimeWarp two_to_one = phrase_warp(0, 0.3, 0.6, 1.0, 0, 0.4, 0.41, 1.2);
  EXPECT_EQ(two_to_one.source_landmarks(), (std::vector<double>{0, 0.3, 1.0}));
  EXPECT_DOUBLE_EQ(two_to_one.to_target(0.3), 0.4);
  EXPECT_DOUBLE_EQ(two_to_one.to_target(1.0), 1.2);
  // A peak within 20 ms of the phrase's end gives way to the end.
  const TimeWarp at_end = phrase_warp(0, 0.3, 0.3, 0.31, 0, 0.3, 0.3, 0.31);
  EXPECT_EQ(at_end.target_landmarks(), (std::vector<double>{0, 0.31}));
  // The delivery cost's term is that warp's.
  double squares = 0;
  for (const double r : two_to_one.log_rates()) squares += r * r;
  EXPECT_DOUBLE_EQ(phrase_warp_squared_log_rates(0, 0.3, 0.6, 1.0, 0, 0.4, 0.41, 1.2), squares);
}

}  // namespace
}  // namespace swh::synth
