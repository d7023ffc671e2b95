// The costs of unit selection.
#include "synth/costs.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "synth/time_warp.hpp"

namespace swh::synth {
namespace {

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
  // The warp realization will play the motion through, both measured from their phrase's start.
  const double cost = phrase_warp_squared_log_rates(
      0, m.first_peak_s - m.phrase_start_s, m.last_peak_s - m.phrase_start_s,
      m.phrase_end_s - m.phrase_start_s, 0, s.first_peak_s - s.phrase_start_s,
      s.last_peak_s - s.phrase_start_s, s.phrase_end_s - s.phrase_start_s);
  return weights.delivery * cost;
}

double join_pitch_ratio(const UnitLibrary& library, std::size_t from, std::size_t to) {
  if (library.contiguous_sounds(from, to)) return 1;
  const SoundFeatures& a = library.sounds()[from];
  const SoundFeatures& b = library.sounds()[to];
  return a.next_peak_f0_hz > 0 && b.first_peak_f0_hz > 0 ? b.first_peak_f0_hz / a.next_peak_f0_hz
         : a.f0_end_hz > 0 && b.f0_start_hz > 0          ? b.f0_start_hz / a.f0_end_hz
                                                         : 1.0;
}

double sound_splice_cost(const UnitLibrary& library, std::size_t from, std::size_t to,
                         const CostWeights& weights) {
  return weights.pitch * squared_log(join_pitch_ratio(library, from, to));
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
