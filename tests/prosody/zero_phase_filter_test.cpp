// Zero-phase low-pass: passes slow motion unchanged and in time, removes jitter.
#include "prosody/zero_phase_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swh/error.hpp"

namespace swh::prosody {
namespace {

constexpr double kRate = 120.0;  // motion capture frames per second

std::vector<double> sine(double hz, double amplitude, std::size_t n, double phase = 0.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = amplitude * std::sin(2 * std::numbers::pi * hz * static_cast<double>(i) / kRate + phase);
  }
  return x;
}

TEST(ZeroPhaseLowPass, ConstantStaysConstantToTheEdges) {
  std::vector<double> x(50, 3.25);
  for (double y : zero_phase_low_pass(x, 6.0, kRate)) EXPECT_NEAR(y, 3.25, 1e-9);
}

TEST(ZeroPhaseLowPass, SlowMotionKeepsAmplitudeAndPeakTimes) {
  std::vector<double> x = sine(1.0, 1.0, 600);
  std::vector<double> y = zero_phase_low_pass(x, 10.0, kRate);
  // Away from the edges the output matches sample by sample: no lag, gain ~1.
  for (std::size_t i = 120; i < 480; ++i) EXPECT_NEAR(y[i], x[i], 0.01) << i;
  auto peak = [](const std::vector<double>& v, std::size_t from, std::size_t to) {
    return std::max_element(v.begin() + from, v.begin() + to) - v.begin();
  };
  EXPECT_EQ(peak(y, 120, 240), peak(x, 120, 240));
}

TEST(ZeroPhaseLowPass, RemovesJitter) {
  std::vector<double> slow = sine(0.5, 1.0, 1200);
  std::vector<double> jitter = sine(40.0, 0.2, 1200, 0.3);
  std::vector<double> x(slow.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = slow[i] + jitter[i];
  std::vector<double> y = zero_phase_low_pass(x, 6.0, kRate);
  double worst = 0;
  for (std::size_t i = 60; i < 1140; ++i) worst = std::max(worst, std::abs(y[i] - slow[i]));
  EXPECT_LT(worst, 0.005) << "40 Hz jitter of 0.2 survives as " << worst;
}

TEST(ZeroPhaseLowPass, InPlaceAndTinyInputs) {
  std::vector<double> x = sine(2.0, 1.0, 100);
  std::vector<double> expected = zero_phase_low_pass(x, 8.0, kRate);
  zero_phase_low_pass(x, x, 8.0, kRate);
  EXPECT_EQ(x, expected);
  EXPECT_TRUE(zero_phase_low_pass(std::vector<double>{}, 8.0, kRate).empty());
  EXPECT_EQ(zero_phase_low_pass(std::vector<double>{4.0}, 8.0, kRate), std::vector<double>{4.0});
  std::vector<double> two = zero_phase_low_pass(std::vector<double>{1.0, 1.0}, 8.0, kRate);
  EXPECT_NEAR(two[1], 1.0, 1e-9);
}

TEST(ZeroPhaseLowPass, RefusesCutoffsOutsideTheBand) {
  std::vector<double> x(10, 1.0);
  EXPECT_THROW(zero_phase_low_pass(x, 0.0, kRate), Error);
  EXPECT_THROW(zero_phase_low_pass(x, 60.0, kRate), Error);
  EXPECT_THROW(zero_phase_low_pass(x, NAN, kRate), Error);
  std::vector<double> short_out(3);
  EXPECT_THROW(zero_phase_low_pass(x, short_out, 6.0, kRate), Error);
}

}  // namespace
}  // namespace swh::prosody
