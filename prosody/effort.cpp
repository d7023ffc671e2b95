// Hand effort: points found by name, gaps filled, centre filtered, differentiated.
#include "prosody/effort.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/text.hpp"
#include "prosody/zero_phase_filter.hpp"
#include "swh/error.hpp"

namespace swh::prosody {
namespace {

// The side a point's name gives, and the name without it; nullopt-like: `found` false.
struct SidedName {
  bool found = false;
  Side side = Side::left;
  std::string rest;
};

SidedName sided(const std::string& label) {
  const std::string name = ascii_uppercase(label.substr(label.rfind(':') + 1));
  SidedName s;
  for (const auto& [prefix, side] :
       {std::pair{"LEFT", Side::left}, std::pair{"RIGHT", Side::right}, std::pair{"L_", Side::left},
        std::pair{"R_", Side::right}, std::pair{"L", Side::left}, std::pair{"R", Side::right}}) {
    const std::string p = prefix;
    if (name.size() > p.size() && name.starts_with(p)) {
      s.found = true;
      s.side = side;
      s.rest = name.substr(p.size());
      return s;
    }
  }
  return s;
}

// One point's positions with its unseen frames filled in: linearly between the frames seen
// on either side, held from the nearest seen frame at the ends. False when never seen.
bool filled_track(const PointTracks& t, std::size_t point, std::vector<std::array<double, 3>>& out,
                  std::vector<bool>& filled, std::vector<TrackGap>& gaps) {
  out.resize(t.frames);
  filled.assign(t.frames, false);
  std::ptrdiff_t last_seen = -1;
  for (std::size_t f = 0; f <= t.frames; ++f) {
    const bool seen = f < t.frames && t.seen[t.index(f, point)];
    if (f < t.frames && seen) out[f] = t.positions[t.index(f, point)];
    if (!seen && f < t.frames) continue;
    // A run of unseen frames ends before f (or at the end of the take).
    const auto gap_from = static_cast<std::size_t>(last_seen + 1);
    if (gap_from < f) {
      if (last_seen < 0 && f == t.frames) return false;
      for (std::size_t g = gap_from; g < f; ++g) {
        filled[g] = true;
        if (last_seen < 0) {
          out[g] = out[f];
        } else if (f == t.frames) {
          out[g] = out[static_cast<std::size_t>(last_seen)];
        } else {
          const double a =
              static_cast<double>(g - gap_from + 1) / static_cast<double>(f - gap_from + 1);
          for (int k = 0; k < 3; ++k)
            out[g][k] = (1 - a) * out[static_cast<std::size_t>(last_seen)][k] + a * out[f][k];
        }
      }
      gaps.push_back({t.labels[point], gap_from, f - gap_from});
    }
    last_seen = static_cast<std::ptrdiff_t>(f);
  }
  return true;
}

// Central differences (one-sided at the ends), per second.
std::vector<std::array<double, 3>> derivative(const std::vector<std::array<double, 3>>& x,
                                              double rate) {
  std::vector<std::array<double, 3>> d(x.size());
  for (std::size_t f = 0; f < x.size(); ++f) {
    const std::size_t a = f > 0 ? f - 1 : f, b = f + 1 < x.size() ? f + 1 : f;
    for (int k = 0; k < 3; ++k)
      d[f][k] = b > a ? (x[b][k] - x[a][k]) * rate / static_cast<double>(b - a) : 0;
  }
  return d;
}

double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace

std::vector<std::size_t> hand_points(const std::vector<std::string>& labels, Side side) {
  std::vector<std::size_t> points;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const SidedName s = sided(labels[i]);
    if (!s.found || s.side != side) continue;
    for (const char* part : {"HAND", "HAN", "HND", "FIN", "WR"}) {
      if (s.rest.find(part) != std::string::npos) {
        points.push_back(i);
        break;
      }
    }
  }
  return points;
}

Effort motion_effort(const PointTracks& tracks, const EffortOptions& options) {
  if (!(tracks.rate_hz > 0) || tracks.frames < 2 || tracks.labels.empty()) {
    ErrorPosition where;
    where.source = tracks.source;
    throw Error(Errc::invalid_argument, "the motion has no rate, points or frames to measure",
                where);
  }
  Effort e;
  e.rate_hz = tracks.rate_hz;
  e.frames = tracks.frames;
  for (Side side : {Side::left, Side::right}) {
    const std::string side_name(kSideNames[side]);
    const std::vector<std::string>& named =
        side == Side::left ? options.left_hand : options.right_hand;
    std::vector<std::size_t> points;
    for (const std::string& label : named) {
      const auto it = std::find(tracks.labels.begin(), tracks.labels.end(), label);
      if (it == tracks.labels.end()) {
        throw Error(Errc::invalid_argument, "the motion has no point \"" + label + "\"",
                    ErrorPosition::of(tracks.source),
                    "name points the take has (swh probe lists them)");
      }
      points.push_back(static_cast<std::size_t>(it - tracks.labels.begin()));
    }
    if (named.empty()) points = hand_points(tracks.labels, side);
    HandEffort hand;
    hand.side = side;
    std::vector<std::array<double, 3>> centre(tracks.frames, {0, 0, 0});
    hand.interpolated.assign(tracks.frames, false);
    std::vector<std::array<double, 3>> track;
    std::vector<bool> filled;
    for (std::size_t p : points) {
      if (!filled_track(tracks, p, track, filled, e.gaps)) {
        e.notes.push_back(tracks.labels[p] + " is never seen: left out of the " + side_name +
                          " hand");
        continue;
      }
      hand.labels.push_back(tracks.labels[p]);
      for (std::size_t f = 0; f < tracks.frames; ++f) {
        for (int k = 0; k < 3; ++k) centre[f][k] += track[f][k];
        if (filled[f]) hand.interpolated[f] = true;
      }
    }
    if (hand.labels.empty()) {
      e.notes.push_back("no " + side_name + " hand point found");
      continue;
    }
    const double n = static_cast<double>(hand.labels.size());
    for (auto& c : centre)
      for (double& x : c) x /= n;
    if (options.cutoff_hz > 0 && options.cutoff_hz < 0.5 * tracks.rate_hz) {
      std::vector<double> axis(tracks.frames);
      for (int k = 0; k < 3; ++k) {
        for (std::size_t f = 0; f < tracks.frames; ++f) axis[f] = centre[f][k];
        axis = zero_phase_low_pass(axis, options.cutoff_hz, tracks.rate_hz);
        for (std::size_t f = 0; f < tracks.frames; ++f) centre[f][k] = axis[f];
      }
    }
    const auto velocity = derivative(centre, tracks.rate_hz);
    const auto acceleration = derivative(velocity, tracks.rate_hz);
    for (std::size_t f = 0; f < tracks.frames; ++f) {
      const double speed = norm(velocity[f]);
      hand.speed.push_back(speed);
      hand.acceleration.push_back(norm(acceleration[f]));
      hand.energy.push_back(0.5 * options.hand_mass_fraction * speed * speed);
    }
    e.hands.push_back(std::move(hand));
  }
  if (e.hands.empty()) {
    throw Error(Errc::not_found, "no hand or wrist point among the motion's points",
                ErrorPosition::of(tracks.source),
                "name them with the hand options (e.g. LWRA,LWRB,LFIN)");
  }
  return e;
}

}  // namespace swh::prosody
