// Timecode placement, sound refinement and drift of a take's streams.
#include "ingest/sync.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ingest/audio_lag.hpp"
#include "swh/error.hpp"

namespace swh::ingest {
namespace {

constexpr double kSecondsPerDay = 86400;
constexpr double kClearMatch = 3;      // GCC-PHAT peak over the next best: a match, not a guess
constexpr double kCoarseWindow_s = 4;  // 100 ppm of drift smears it by 0.4 ms only

// The difference of two times of day, taking the shorter way round midnight.
double day_difference(double later, double earlier) {
  double d = std::fmod(later - earlier, kSecondsPerDay);
  if (d > kSecondsPerDay / 2) d -= kSecondsPerDay;
  if (d <= -kSecondsPerDay / 2) d += kSecondsPerDay;
  return d;
}

std::string milliseconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.3f ms", seconds * 1000);
  return text;
}

struct SoundMatch {
  double offset_s = 0, drift = 0, confidence = 0;
  int windows = 0;  // windows the drift was fitted over (0: one match over the whole sound)
};

double rms(std::span<const float> x) {
  double sum = 0;
  for (float v : x) sum += static_cast<double>(v) * v;
  return x.empty() ? 0 : std::sqrt(sum / static_cast<double>(x.size()));
}

// Where `other`'s first sample lies in `reference`, looked for within ±search_s of `expected_s`.
std::optional<AudioLag> locate(std::span<const float> reference, std::span<const float> other,
                               int rate, double expected_s, double search_s) {
  const auto at = [&](double seconds) {
    return static_cast<std::ptrdiff_t>(std::floor(seconds * rate));
  };
  std::ptrdiff_t first = std::max<std::ptrdiff_t>(0, at(expected_s - search_s));
  std::ptrdiff_t last = std::min<std::ptrdiff_t>(
      static_cast<std::ptrdiff_t>(reference.size()),
      at(expected_s + search_s) + static_cast<std::ptrdiff_t>(other.size()) + 1);
  if (last - first < static_cast<std::ptrdiff_t>(rate / 10))
    return std::nullopt;  // under 0.1 s in common
  std::span<const float> part =
      reference.subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(last - first));
  const double local_expected = expected_s - static_cast<double>(first) / rate;
  AudioLag lag = estimate_audio_lag(part, other, rate, std::fabs(local_expected) + search_s);
  if (std::fabs(lag.lag_s - local_expected) > search_s) return std::nullopt;
  lag.lag_s += static_cast<double>(first) / rate;
  return lag;
}

SoundMatch match_sound(const formats::TakeStream& reference, const formats::TakeStream& other,
                       double expected_s, const SyncSettings& settings) {
  SoundMatch match;
  const int rate = reference.sound_rate;
  // A drifting clock smears a match over a long take, so a long take is first matched by its
  // loudest few seconds alone.
  const std::size_t coarse = static_cast<std::size_t>(kCoarseWindow_s * rate);
  std::size_t coarse_begin = 0;
  std::span<const float> coarse_part(other.sound);
  if (other.sound.size() > 2 * coarse) {
    double loudest = -1;
    for (std::size_t begin = 0; begin + coarse <= other.sound.size(); begin += coarse / 2) {
      double level = rms(std::span<const float>(other.sound.data() + begin, coarse));
      if (level > loudest) {
        loudest = level;
        coarse_begin = begin;
      }
    }
    coarse_part = std::span<const float>(other.sound.data() + coarse_begin, coarse);
  }
  const double coarse_start_s = static_cast<double>(coarse_begin) / rate;
  std::optional<AudioLag> whole =
      locate(reference.sound, coarse_part, rate, expected_s + coarse_start_s, settings.search_s);
  if (!whole) return match;
  match.offset_s = whole->lag_s - coarse_start_s;
  match.confidence = whole->confidence;
  const double length_s = static_cast<double>(other.sound.size()) / rate;
  if (whole->confidence < kClearMatch || length_s < settings.drift_min_span_s) return match;

  // Windows across the take, each found near where the whole match puts it; a line through
  // their lags gives the offset at the first sample and the drift.
  const std::size_t window = static_cast<std::size_t>(settings.drift_window_s * rate);
  double floor_rms = 0.1 * rms(other.sound);
  std::vector<double> t, lag;
  for (std::size_t begin = 0; begin + window <= other.sound.size(); begin += window) {
    std::span<const float> piece(other.sound.data() + begin, window);
    if (rms(piece) < floor_rms) continue;  // silence matches nothing
    const double start_s = static_cast<double>(begin) / rate;
    std::optional<AudioLag> found =
        locate(reference.sound, piece, rate, match.offset_s + start_s, 0.05);
    if (!found || found->confidence < kClearMatch) continue;
    t.push_back(start_s);
    lag.push_back(found->lag_s - start_s);
  }
  if (t.size() < 3 || t.back() - t.front() < settings.drift_min_span_s / 2) return match;
  double mean_t = 0, mean_lag = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    mean_t += t[i];
    mean_lag += lag[i];
  }
  mean_t /= static_cast<double>(t.size());
  mean_lag /= static_cast<double>(t.size());
  double stt = 0, stl = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stt += (t[i] - mean_t) * (t[i] - mean_t);
    stl += (t[i] - mean_t) * (lag[i] - mean_lag);
  }
  match.drift = stl / stt;
  match.offset_s = mean_lag - match.drift * mean_t;
  match.windows = static_cast<int>(t.size());
  return match;
}

std::size_t choose_reference(const std::vector<formats::TakeStream>& streams) {
  auto first = [&](auto wanted) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < streams.size(); ++i)
      if (wanted(streams[i])) return i;
    return std::nullopt;
  };
  if (auto i = first([](const formats::TakeStream& s) {
        return s.kind == StreamKind::audio && !s.starts.empty();
      }))
    return *i;
  if (auto i = first([](const formats::TakeStream& s) { return s.kind == StreamKind::audio; }))
    return *i;
  if (auto i = first([](const formats::TakeStream& s) { return !s.starts.empty(); })) return *i;
  return 0;
}

// Two recorded starts of one file, compared.
void compare_starts(const formats::TakeStream& s, StreamPlacement& p, double tolerance_s) {
  if (s.starts.size() < 2) return;
  double difference = day_difference(s.starts[1].time_of_day_s, s.starts[0].time_of_day_s);
  if (std::fabs(difference) > tolerance_s) {
    p.flagged = true;
    p.confidence = 0.2;
    p.note = s.starts[0].source + " gives " + s.starts[0].timecode + " but " + s.starts[1].source +
             " gives " + s.starts[1].timecode + " (" + milliseconds(difference) +
             "): check which the recorder trusts, then set the offset with `swh sync override`";
  } else {
    p.confidence = std::max(p.confidence, 1.0);
    p.note = s.starts[1].source + " agrees (" + milliseconds(difference) + ")";
  }
}

}  // namespace

bool TakeSync::flagged() const {
  return std::any_of(streams.begin(), streams.end(),
                     [](const StreamPlacement& p) { return p.flagged; });
}

TakeSync sync_take(const std::vector<formats::TakeStream>& streams, const SyncSettings& settings) {
  if (streams.empty())
    throw Error(Errc::invalid_argument, "a take needs at least one stream to sync");
  const double tolerance_s = settings.tolerance_frames / settings.session_rate.fps.to_double();
  TakeSync sync;
  sync.reference = choose_reference(streams);
  const formats::TakeStream& reference = streams[sync.reference];
  std::optional<double> reference_time;
  if (!reference.starts.empty()) reference_time = reference.starts.front().time_of_day_s;
  sync.streams.resize(streams.size());

  for (std::size_t i = 0; i < streams.size(); ++i) {
    const formats::TakeStream& s = streams[i];
    StreamPlacement& p = sync.streams[i];
    if (i == sync.reference) {
      p.method = "reference" + (s.starts.empty() ? std::string(" (no recorded timecode)")
                                                 : ": " + s.starts.front().source);
      p.confidence = s.starts.empty() ? 0.5 : 0.8;
      compare_starts(s, p, tolerance_s);
      if (s.starts.empty())
        p.note = s.timecode_problem + "; the other streams are placed against it by sound";
      continue;
    }
    std::optional<double> by_timecode;
    if (reference_time && !s.starts.empty())
      by_timecode = day_difference(s.starts.front().time_of_day_s, *reference_time);
    if (s.kind == StreamKind::motion) continue;  // placed below, after the markers

    const bool can_match =
        !s.sound.empty() && !reference.sound.empty() && s.sound_rate == reference.sound_rate;
    SoundMatch sound;
    if (can_match) sound = match_sound(reference, s, by_timecode.value_or(0.0), settings);
    const bool heard = sound.confidence >= kClearMatch;
    if (by_timecode && heard) {
      double difference = sound.offset_s - *by_timecode;
      p.offset_s = sound.offset_s;
      p.drift = sound.drift;
      p.method = s.starts.front().source + ", refined by GCC-PHAT against " + reference.file_name;
      if (std::fabs(difference) > tolerance_s) {
        p.flagged = true;
        p.confidence = 0.2;
        p.note = "the timecode (" + s.starts.front().timecode + ") places it " +
                 milliseconds(*by_timecode) + " but its sound matches at " +
                 milliseconds(sound.offset_s) +
                 ": the camera's timecode is wrong or the files are of different takes";
      } else {
        p.confidence = 1.0;
        p.note = "sound within " + milliseconds(difference) + " of the timecode";
      }
    } else if (by_timecode) {
      p.offset_s = *by_timecode;
      p.method = s.starts.front().source;
      p.confidence = 0.8;
      if (s.starts.front().confidence) {
        // A clock that knows how sure it is: a recorded camera's, fitted over its frames.
        p.confidence = *s.starts.front().confidence;
        p.note = "placed by the camera's own clock, to well under a frame";
      } else if (s.kind == StreamKind::audio || s.kind == StreamKind::video) {
        p.confidence = 0.6;
        p.note = can_match ? "its sound does not clearly match the reference's: placed by timecode "
                             "alone, to the frame"
                 : s.sound.empty()
                     ? "no sound to refine it by: placed by timecode alone, to the frame"
                     : "its sound is at another sample rate than the reference's: placed by "
                       "timecode alone";
      }
      compare_starts(s, p, tolerance_s);
    } else if (heard) {
      p.offset_s = sound.offset_s;
      p.drift = sound.drift;
      p.method = "GCC-PHAT against " + reference.file_name + " (no recorded timecode)";
      p.confidence = 0.8;
      p.note = s.timecode_problem;
    } else {
      p.flagged = true;
      p.method = "unplaced";
      p.note = (s.starts.empty() ? s.timecode_problem : "the reference has no timecode") +
               (can_match ? ", and its sound does not match the reference's" : "") +
               ": set its offset with `swh sync override`";
    }
    if (heard && sound.windows > 0) {
      p.note += "; drift fitted over " + std::to_string(sound.windows) + " windows";
    }
  }

  // A skeleton solved from the take's markers shares their frames; otherwise nothing says
  // where it lies.
  for (std::size_t i = 0; i < streams.size(); ++i) {
    if (i == sync.reference || streams[i].kind != StreamKind::motion) continue;
    StreamPlacement& p = sync.streams[i];
    for (std::size_t m = 0; m < streams.size(); ++m) {
      const formats::TakeStream& markers = streams[m];
      if (markers.kind != StreamKind::markers || sync.streams[m].method == "unplaced") continue;
      if (std::fabs(markers.rate_hz - streams[i].rate_hz) > 1e-6 * markers.rate_hz ||
          std::llabs(markers.frames - streams[i].frames) > 1)
        continue;
      p = sync.streams[m];
      p.method = "the frames of " + markers.file_name + " (" + sync.streams[m].method + ")";
      p.note = "same rate and frame count as the markers it was solved from";
      break;
    }
    if (p.method.empty()) {
      p.method = "placed at the reference's start";
      p.confidence = 0.2;
      p.note =
          "BVH carries no timecode and no C3D of the take has its frames: check it, or set its "
          "offset with `swh sync override`";
    }
  }

  const double reference_length = reference.duration_s;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    StreamPlacement& p = sync.streams[i];
    if (reference_time)
      p.time_of_day_s = std::fmod(*reference_time + p.offset_s + kSecondsPerDay, kSecondsPerDay);
    if (i == sync.reference || p.method == "unplaced") continue;
    const double end = p.offset_s + streams[i].duration_s * (1 + p.drift);
    // Two clocks that both know the time of day (a recorded camera's part after a restart, and
    // the part before it) place streams that follow one another truly: no overlap is needed.
    const bool both_clocked = !streams[i].starts.empty() && streams[i].starts.front().confidence &&
                              !reference.starts.empty() && reference.starts.front().confidence;
    if (!both_clocked && (end <= 0 || p.offset_s >= reference_length)) {
      ErrorPosition where;
      where.source = streams[i].path;
      where.time_s = p.offset_s;
      throw Error(Errc::invalid_argument,
                  streams[i].file_name + " (" + p.method + ") lies " + milliseconds(p.offset_s) +
                      " from " + reference.file_name + ", outside its " +
                      std::to_string(reference_length) + " s: the streams do not overlap in time",
                  where, "ingest the files of one take together; check the devices' timecode");
    }
  }
  return sync;
}

}  // namespace swh::ingest
