// A camera's frames on the session's clock. A frame reaches the host some time after the camera
// stamped it (transfer, the driver, scheduling): its arrival is never earlier than its exposure
// plus a least latency. With the camera's own timestamps, the line that maps them to the host's
// real time is the one that lies under every (camera time, arrival) point and as close to them
// as possible on the whole: it takes the camera's clock rate (its drift against the host) and the
// least latency out, and what is left over is the arrival jitter. Without camera timestamps the
// frame count at the nominal rate stands in for them. The host's real time is the studio's time
// of day (NTP/PTP keep it, as jam-sync keeps the recorders), which is the session's timecode.
//
//   CameraClock clock(ClockSource::camera, 30.0);   // the camera's nominal frame rate
//   for (frame : frames) clock.add({frame.id, frame.device_ns, frame.host_ns});
//   const CameraClockFit fit = clock.fit();
//   std::int64_t at = fit.real_time_ns(sample);      // host real time, least latency
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"
#include "swh/enum_names.hpp"

namespace swh::capture {

// Where a frame's time came from.
enum class ClockSource {
  camera,        // the camera's own timestamp (GigE Vision, USB3 Vision), fitted to real time
  driver,        // the kernel's timestamp of the frame (V4L2), already on the host's clock
  host_arrival,  // when the host received it: the frame count at the nominal rate is fitted
};
inline constexpr EnumNames<ClockSource, 3> kClockSourceNames{
    "camera clock source", {"camera clock", "driver clock", "host arrival"}};

struct ClockSample {
  std::uint64_t frame_id = 0;             // the camera's count (gaps are lost frames)
  std::optional<std::int64_t> device_ns;  // the camera's timestamp, in its nanoseconds
  std::int64_t host_ns = 0;               // host real time (CLOCK_REALTIME) of arrival or stamp
};

struct CameraClockFit {
  ClockSource source = ClockSource::host_arrival;
  // host real time = origin_ns + rate * (x - x0), x being the camera's time in nanoseconds (or,
  // without one, the frame count's nominal time since the first frame); x0 is the first
  // sample's, so that the numbers stay exact.
  std::int64_t x0_ns = 0;
  std::uint64_t first_frame_id = 0;
  double nominal_fps = 25;
  std::int64_t origin_ns = 0;
  double rate = 1.0;    // the host's seconds per camera second
  double jitter_s = 0;  // the spread (standard deviation) of arrivals about their mean latency
  std::size_t samples = 0;
  double span_s = 0;  // from the first sample to the last, camera time

  // The frame's time on the host's real-time clock, in nanoseconds since the epoch: when it
  // would have arrived with the least latency seen (a driver's stamp as it is).
  std::int64_t real_time_ns(const ClockSample& frame) const;
  // The camera's clock rate against the host's, in parts per million (positive: fast).
  double drift_ppm() const { return (1.0 / rate - 1.0) * 1e6; }
};

class CameraClock {
 public:
  // `source`: camera (samples carry device_ns), driver or host_arrival (the frame ids at
  // `nominal_fps` are the time fitted).
  CameraClock(ClockSource source, double nominal_fps);

  // Samples come in frame order. Throws swh::Error (invalid_argument) for a camera sample
  // without a camera time, or one whose frame id or camera time does not increase.
  void add(const ClockSample& sample);
  // The fit of what was added so far; needs one sample. Over less than 10 s the rate is taken
  // as 1 (50 ppm of drift is half a millisecond there), and so is a fit that finds the camera
  // more than 0.1% off (a clock that jumped, not one that drifts).
  CameraClockFit fit() const;
  std::size_t size() const { return xs_.size(); }

 private:
  ClockSource source_;
  double nominal_fps_;
  std::uint64_t first_frame_id_ = 0, last_frame_id_ = 0;
  std::int64_t x0_ns_ = 0, host0_ns_ = 0;
  std::vector<std::int64_t> xs_, ys_;  // camera (or nominal) and host times, from the first
  std::vector<std::size_t> hull_;      // the lower convex hull of (x, y), indices in order
};

// The host's local time zone at that real time (nanoseconds since the epoch): seconds east of
// UTC, summer time included.
int local_utc_offset_s(std::int64_t real_time_ns);
// A real time as the time of day in a zone `utc_offset_s` east of UTC, in seconds since
// midnight; the day wraps.
double time_of_day_s(std::int64_t real_time_ns, int utc_offset_s);
// That time of day as the timecode label of the frame it falls in, at the session's rate.
Timecode timecode_at(double time_of_day_s, const FrameRate& rate);
// A confidence 0–1 for a placement by this clock, for the sync report: 0.9 for a camera or
// driver clock without jitter over at least 2 s of frames, 0.6 for host arrival so; less with
// jitter (half at a frame period's) and with fewer frames (half at none).
double clock_confidence(const CameraClockFit& fit, double nominal_fps);

}  // namespace swh::capture
