// A camera's clock fitted to the host's: simulated frames whose truth is known (a camera that
// drifts, arrivals late by random amounts, frames lost), then the fit's drift, origin and jitter
// against that truth.
#include "capture/camera_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random.hpp"
#include "swh/error.hpp"

namespace swh::capture {
namespace {

constexpr std::int64_t kEpoch = 1'765'958'400'000'000'000;  // 2025-12-17 08:00 UTC, in ns

struct SimulatedCamera {
  double fps = 30, drift_ppm = 0, least_latency_s = 0.004, mean_extra_latency_s = 0.002;
  std::int64_t device_start_ns = 123'456'789'000;
};

// Frames of `seconds`, every `lose_every`-th lost; returns the samples and the true exposure
// time (host real time) of each.
std::vector<std::pair<ClockSample, std::int64_t>> record(const SimulatedCamera& c, double seconds,
                                                         int lose_every, std::uint64_t seed) {
  Random random(seed);
  std::vector<std::pair<ClockSample, std::int64_t>> frames;
  const auto count = static_cast<std::uint64_t>(seconds * c.fps);
  for (std::uint64_t i = 0; i < count; ++i) {
    if (lose_every > 0 && i % static_cast<std::uint64_t>(lose_every) == 7) continue;
    const double host_s = static_cast<double>(i) / c.fps;  // exposure, host seconds
    const double device_s = host_s * (1 + c.drift_ppm * 1e-6);
    const double late = c.least_latency_s - c.mean_extra_latency_s * std::log(1 - random.uniform());
    ClockSample s;
    s.frame_id = i + 1;
    s.device_ns = c.device_start_ns + std::llround(device_s * 1e9);
    s.host_ns = kEpoch + std::llround((host_s + late) * 1e9);
    frames.push_back({s, kEpoch + std::llround(host_s * 1e9)});
  }
  return frames;
}

TEST(CameraClock, TheCameraClocksDriftAndTheArrivalJitterAreTakenOut) {
  SimulatedCamera camera;
  camera.drift_ppm = 60;
  const auto frames = record(camera, 600, 50, 1);
  CameraClock clock(ClockSource::camera, camera.fps);
  for (const auto& [sample, truth] : frames) clock.add(sample);
  const CameraClockFit fit = clock.fit();
  EXPECT_NEAR(fit.drift_ppm(), 60, 1);
  EXPECT_GT(fit.jitter_s, 0.001);
  EXPECT_LT(fit.jitter_s, 0.003);
  // Every frame lands within a millisecond of its exposure plus the least latency.
  double worst = 0;
  for (const auto& [sample, truth] : frames) {
    const double error_s =
        static_cast<double>(fit.real_time_ns(sample) - truth) * 1e-9 - camera.least_latency_s;
    worst = std::max(worst, std::abs(error_s));
  }
  EXPECT_LT(worst, 0.001);
  // Without the fit the arrival times would be off by the jitter: several milliseconds.
  double arrival_worst = 0;
  for (const auto& [sample, truth] : frames)
    arrival_worst = std::max(arrival_worst, static_cast<double>(sample.host_ns - truth) * 1e-9);
  EXPECT_GT(arrival_worst, 0.01);
  EXPECT_GT(clock_confidence(fit, camera.fps), 0.8);
}

TEST(CameraClock, WithoutCameraTimesTheFrameCountIsTheClock) {
  SimulatedCamera camera;
  const auto frames = record(camera, 60, 10, 2);
  CameraClock clock(ClockSource::host_arrival, camera.fps);
  for (const auto& [sample, truth] : frames) clock.add({sample.frame_id, {}, sample.host_ns});
  const CameraClockFit fit = clock.fit();
  EXPECT_NEAR(fit.drift_ppm(), 0, 5);
  for (const auto& [sample, truth] : frames) {
    const double error_s =
        static_cast<double>(fit.real_time_ns({sample.frame_id, {}, 0}) - truth) * 1e-9;
    EXPECT_NEAR(error_s, camera.least_latency_s, 0.001) << sample.frame_id;
  }
  EXPECT_LT(clock_confidence(fit, camera.fps), 0.61);
}

TEST(CameraClock, AShortTakeRunsAtRateOneAndADriverStampIsKept) {
  SimulatedCamera camera;
  camera.drift_ppm = 40;  // 0.2 ms over 5 s: not worth fitting
  const auto frames = record(camera, 5, 0, 3);
  CameraClock clock(ClockSource::camera, camera.fps);
  for (const auto& [sample, truth] : frames) clock.add(sample);
  const CameraClockFit fit = clock.fit();
  EXPECT_EQ(fit.rate, 1.0);
  for (const auto& [sample, truth] : frames)
    EXPECT_NEAR(static_cast<double>(fit.real_time_ns(sample) - truth) * 1e-9,
                camera.least_latency_s, 0.0005);

  CameraClock driver(ClockSource::driver, 30);
  driver.add({1, {}, kEpoch});
  driver.add({2, {}, kEpoch + 33'000'000});
  EXPECT_EQ(driver.fit().real_time_ns({2, {}, kEpoch + 33'000'000}), kEpoch + 33'000'000);
}

TEST(CameraClock, FramesOutOfOrderAndMissingCameraTimesAreRefused) {
  CameraClock clock(ClockSource::camera, 30);
  EXPECT_THROW(clock.fit(), Error);
  EXPECT_THROW(clock.add({1, {}, kEpoch}), Error);
  clock.add({5, 1000, kEpoch});
  EXPECT_THROW(clock.add({5, 2000, kEpoch}), Error);
  EXPECT_THROW(clock.add({6, 1000, kEpoch}), Error) << "a camera clock that went back";
  EXPECT_THROW(CameraClock(ClockSource::camera, 0), Error);
  clock.add({6, 34'000'000, kEpoch + 34'000'000});
  EXPECT_EQ(clock.size(), 2u);
}

TEST(CameraClock, RealTimeAsTimeOfDayAndTimecode) {
  // 12:00:00.5 local: midnight local plus 12.5 hours, whatever the zone.
  const time_t now = static_cast<time_t>(kEpoch / 1'000'000'000);
  tm local{};
  localtime_r(&now, &local);
  local.tm_hour = 12;
  local.tm_min = local.tm_sec = 0;
  const std::int64_t noon = std::int64_t{mktime(&local)} * 1'000'000'000 + 500'000'000;
  EXPECT_NEAR(time_of_day_s(noon, local_utc_offset_s(noon)), 43200.5, 1e-6);
  EXPECT_NEAR(time_of_day_s(kEpoch, 0), 8 * 3600, 1e-6) << "08:00 UTC";
  EXPECT_NEAR(time_of_day_s(kEpoch, -9 * 3600), 23 * 3600, 1e-6) << "the day before, in Alaska";
  EXPECT_EQ(timecode_at(43200.5, rates::fps25).to_string(), "12:00:00:12");
  EXPECT_EQ(timecode_at(43200.5, rates::fps29_97_df).to_string(),
            "12:00:00;16");  // DF keeps to the clock
}

}  // namespace
}  // namespace swh::capture
