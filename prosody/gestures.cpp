// Stroke peaks and the speed lows that bound the phases around them.
#include "prosody/gestures.hpp"

#include <algorithm>
#include <cmath>

namespace swh::prosody {
namespace {

// From `from`, in `step` (±1), while the speed keeps falling and the hand is not yet still:
// where a movement ends (or, backwards, begins).
std::size_t movement_end(const std::vector<double>& speed, std::size_t from, int step,
                         double still) {
  std::size_t at = from;
  while (speed[at] > still) {
    if ((step < 0 && at == 0) || (step > 0 && at + 1 >= speed.size())) break;
    const std::size_t next = step < 0 ? at - 1 : at + 1;
    if (speed[next] > speed[at]) break;
    at = next;
  }
  return at;
}

// From `from`, in `step`, past the still frames: where the next movement starts, or
// `from` itself when the hand never moves again.
std::size_t next_movement(const std::vector<double>& speed, std::size_t from, int step,
                          double still) {
  std::size_t at = from;
  while (speed[at] <= still) {
    if ((step < 0 && at == 0) || (step > 0 && at + 1 >= speed.size())) return from;
    at = step < 0 ? at - 1 : at + 1;
  }
  return at;
}

// The fastest frame of the movement that starts at `from` going in `step`.
std::size_t movement_peak(const std::vector<double>& speed, std::size_t from, int step) {
  std::size_t at = from;
  while (!((step < 0 && at == 0) || (step > 0 && at + 1 >= speed.size()))) {
    const std::size_t next = step < 0 ? at - 1 : at + 1;
    if (speed[next] < speed[at]) break;
    at = next;
  }
  return at;
}

// The value below which `share` of `values` lie.
double percentile(std::vector<double> values, double share) {
  const auto at =
      values.begin() + static_cast<std::ptrdiff_t>(share * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

}  // namespace

std::vector<TransitionPoint> propose_transitions(
    const Effort& effort, const std::vector<std::pair<double, double>>& phrases, double reach_s) {
  std::vector<TransitionPoint> out;
  for (const HandEffort& hand : effort.hands) {
    if (hand.energy.empty()) continue;
    const double high = percentile(hand.energy, 0.99);
    for (std::size_t j = 0; j + 1 < phrases.size(); ++j) {
      const double middle = 0.5 * (phrases[j].second + phrases[j + 1].first);
      const auto frame = [&](double t) {
        return static_cast<std::size_t>(std::clamp(std::lround(t * effort.rate_hz), 0L,
                                                   static_cast<long>(hand.energy.size()) - 1));
      };
      const std::size_t from = frame(middle - reach_s), to = frame(middle + reach_s);
      const auto calmest =
          std::min_element(hand.energy.begin() + static_cast<std::ptrdiff_t>(from),
                           hand.energy.begin() + static_cast<std::ptrdiff_t>(to) + 1);
      TransitionPoint p;
      p.side = hand.side;
      p.join = j;
      p.time_s = static_cast<double>(calmest - hand.energy.begin()) / effort.rate_hz;
      p.score = high > 0 ? std::clamp(1 - *calmest / high, 0.0, 1.0) : 1;
      out.push_back(p);
    }
  }
  return out;
}

std::vector<GestureProposal> propose_gestures(const Effort& effort, const GestureOptions& options) {
  std::vector<GestureProposal> out;
  const auto reach = static_cast<std::size_t>(options.neighbourhood_s * effort.rate_hz);
  for (const HandEffort& hand : effort.hands) {
    const std::vector<double>& speed = hand.speed;
    if (speed.size() < 3) continue;
    const double typical_fast = percentile(speed, 0.99);
    if (!(typical_fast > 0)) continue;
    auto time = [&](std::size_t f) { return static_cast<double>(f) / effort.rate_hz; };
    for (std::size_t f = 1; f + 1 < speed.size(); ++f) {
      if (speed[f] < options.min_peak * typical_fast) continue;
      const std::size_t lo = f > reach ? f - reach : 0;
      const std::size_t hi = std::min(speed.size() - 1, f + reach);
      const auto strongest =
          std::max_element(hand.energy.begin() + static_cast<std::ptrdiff_t>(lo),
                           hand.energy.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
      if (static_cast<std::size_t>(strongest - hand.energy.begin()) != f) continue;
      GestureProposal g;
      g.side = hand.side;
      g.stroke_peak_s = time(f);
      g.score = std::min(1.0, speed[f] / typical_fast);
      const double still = options.still * speed[f];
      const std::size_t stroke_start = movement_end(speed, f, -1, still);
      const std::size_t stroke_end = movement_end(speed, f, +1, still);
      // A preparation: a movement of its own that ends where the stroke starts.
      std::size_t preparation_start = stroke_start;
      const std::size_t before = next_movement(speed, stroke_start, -1, still);
      const auto longest_pause =
          static_cast<std::size_t>(options.preparation_pause_s * effort.rate_hz);
      if ((before != stroke_start && stroke_start - before <= longest_pause) ||
          speed[stroke_start] > still)
        preparation_start = movement_end(speed, movement_peak(speed, before, -1), -1, still);
      // A hold: the hand still after the stroke until it moves again; the retraction is that
      // movement, to where it ends.
      std::size_t hold_end = stroke_end, retraction_end = stroke_end;
      const std::size_t after = next_movement(speed, stroke_end, +1, still);
      if (after != stroke_end || speed[stroke_end] > still) {
        hold_end = after > stroke_end && speed[stroke_end] <= still ? after - 1 : stroke_end;
        retraction_end = movement_end(speed, movement_peak(speed, after, +1), +1, still);
      }
      g.preparation_start_s = time(preparation_start);
      g.stroke_start_s = time(stroke_start);
      g.stroke_end_s = time(stroke_end);
      g.hold_end_s = time(hold_end);
      g.retraction_end_s = time(retraction_end);
      out.push_back(g);
    }
  }
  std::sort(out.begin(), out.end(), [](const GestureProposal& a, const GestureProposal& b) {
    return a.stroke_peak_s < b.stroke_peak_s;
  });
  // A peak inside another proposal's preparation or retraction is that movement, not a stroke
  // of its own: of two such, the stronger stays.
  std::vector<bool> dropped(out.size(), false);
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t j = 0; j < out.size(); ++j) {
      if (i == j || dropped[j] || out[i].side != out[j].side) continue;
      const GestureProposal& other = out[j];
      const double t = out[i].stroke_peak_s;
      const bool inside = (t >= other.preparation_start_s && t <= other.stroke_start_s) ||
                          (t >= other.stroke_end_s && t <= other.retraction_end_s);
      if (inside && out[i].score <= other.score) dropped[i] = true;
    }
  }
  std::vector<GestureProposal> kept;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!dropped[i]) kept.push_back(out[i]);
  return kept;
}

}  // namespace swh::prosody
