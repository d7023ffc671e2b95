// The costs of unit selection.
#include "synth/costs.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace swh::synth {
namespace {

// Landmarks closer than this are one: a single peak, or a peak on the phrase's edge.
constexpr double kSameLandmark_s = 0.02;

std::vector<double> landmarks(double start, double first_peak, double last_peak, double end) {
  std::vector<double> out = {start};
  for (const double t : {first_peak, last_peak, end})
    if (t - out.back() >= kSameLandmark_s) out.push_back(t);
  return out;
}

double squared_log(double ratio) {
  const double l = std::log(ratio);
  return l * l;
}

double joints_term(const UnitLibrary& library, std::size_t from, std::size_t to) {
  return library.contiguous_motions(from, to) ? 0 : library.joint_distance(from, to);
}

double outside_term(const UnitLibrary& library, std::size_t from, std::size_t to) {
  if (library.contiguous_motions(from, to)) return 0;
  const double needed = library.options().overlay_s;
  const MotionFeatures& a = library.motions()[from];
  const MotionFeatures& b = library.motions()[to];
  double cost = 0;
  for (const double available : {a.clip_s - a.phrase_end_s, b.phrase_start_s}) {
    const double taken = std::min(needed, std::max(0.0, available));
    const double missing = needed - taken;
    cost += taken * taken + 10 * missing * missing;
  }
  return cost;
}

}  // namespace

double delivery_cost(const UnitLibrary& library, std::size_t sound, std::size_t motion,
                     const CostWeights& weights) {
  const SoundFeatures& s = library.sounds()[sound];
  const MotionFeatures& m = library.motions()[motion];
  // Both measured from their phrase's start, so that a single peak's segments still compare.
  const std::vector<double> to =
      landmarks(0, s.first_peak_s - s.phrase_start_s, s.last_peak_s - s.phrase_start_s,
                s.phrase_end_s - s.phrase_start_s);
  const std::vector<double> from =
      landmarks(0, m.first_peak_s - m.phrase_start_s, m.last_peak_s - m.phrase_start_s,
                m.phrase_end_s - m.phrase_start_s);
  double cost = 0;
  if (to.size() == from.size()) {
    for (std::size_t i = 1; i < to.size(); ++i)
      cost += squared_log((to[i] - to[i - 1]) / (from[i] - from[i - 1]));
  } else {
    // One has two peaks where the other has one: the window between them collapses or opens,
    // so compare what lies before the first peak, after the last, and the phrases' lengths.
    cost += squared_log(to[1] / from[1]);
    cost += squared_log((to.back() - to[to.size() - 2]) / (from.back() - from[from.size() - 2]));
    cost += squared_log(to.back() / from.back());
  }
  return weights.delivery * cost;
}

double sound_splice_cost(const UnitLibrary& library, std::size_t from, std::size_t to,
                         const CostWeights& weights) {
  if (library.contiguous_sounds(from, to)) return 0;
  const SoundFeatures& a = library.sounds()[from];
  const SoundFeatures& b = library.sounds()[to];
  const double ratio = a.next_peak_f0_hz > 0 && b.first_peak_f0_hz > 0
                           ? b.first_peak_f0_hz / a.next_peak_f0_hz
                       : a.f0_end_hz > 0 && b.f0_start_hz > 0 ? b.f0_start_hz / a.f0_end_hz
                                                              : 1.0;
  return weights.pitch * squared_log(ratio);
}

double motion_splice_cost(const UnitLibrary& library, std::size_t from, std::size_t to,
                          const CostWeights& weights) {
  return weights.joints * joints_term(library, from, to) +
         weights.outside * outside_term(library, from, to);
}

SpliceTerms splice_terms(const UnitLibrary& library, std::size_t sound_from,
                         std::size_t motion_from, std::size_t sound_to, std::size_t motion_to,
                         const CostWeights& weights) {
  SpliceTerms t;
  t.joints = weights.joints * joints_term(library, motion_from, motion_to);
  t.pitch = sound_splice_cost(library, sound_from, sound_to, weights);
  t.outside = weights.outside * outside_term(library, motion_from, motion_to);
  return t;
}

}  // namespace swh::synth
