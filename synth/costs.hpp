// The costs of unit selection (paper, section 3.3.1), each a quadratic penalty with a weight:
// differences are penalised directly, ratios by their logarithm.
//
//   delivery(s, m)    the time warp that lays the motion's landmarks (phrase start, first and
//                     last effort peaks, phrase end) on the sound's (phrase start, first and last
//                     pitch peaks, phrase end): Σ log(rate)² over its segments
//   splice(s, m → s', m')
//     joints          mean squared distance (m²) between the joints of m after its phrase and
//                     of m' before its phrase, across the overlay window (0 when m' followed m
//                     in the recording: the recording itself bridges them)
//     pitch           log(f0 of the first peak of s' / f0 of the peak that followed s in its
//                     recording)² (0 when s' followed s; the f0 at the ends when s ended its take)
//     outside         seconds² of the overlay window taken from outside the two phrases, from
//                     their neighbours in the recording, and 10 × those that do not exist
//
//   CostWeights w;  double d = delivery_cost(library, s, m, w);
#pragma once

#include <cstddef>

#include "synth/unit_library.hpp"

namespace swh::synth {

// Defaults bring the terms of a typical splice to a few units each (the paper's good scores
// are 10 to 50 for an utterance).
struct CostWeights {
  double delivery = 10;
  double joints = 100;  // per m²
  double pitch = 30;
  double outside = 10;  // per s²
};

struct SpliceTerms {
  double joints = 0, pitch = 0, outside = 0;  // weighted
  double total() const { return joints + pitch + outside; }
};

double delivery_cost(const UnitLibrary& library, std::size_t sound, std::size_t motion,
                     const CostWeights& weights);
// The f0 of the first peak of sound `to` over that of the peak that followed sound `from` in
// its recording (the f0 at the ends when `from` ended its take; 1 when `to` followed `from`
// or the voice is not known there): the pitch error of the join, which the pitch term
// penalises and realization spreads over the sentence.
double join_pitch_ratio(const UnitLibrary& library, std::size_t from, std::size_t to);
// The splice's pitch term depends on the sounds only and its joints and outside terms on the
// motions only: unit selection uses that.
double sound_splice_cost(const UnitLibrary& library, std::size_t from, std::size_t to,
                         const CostWeights& weights);
double motion_splice_cost(const UnitLibrary& library, std::size_t from, std::size_t to,
                          const CostWeights& weights);
SpliceTerms splice_terms(const UnitLibrary& library, std::size_t sound_from,
                         std::size_t motion_from, std::size_t sound_to, std::size_t motion_to,
                         const CostWeights& weights);

}  // namespace swh::synth
