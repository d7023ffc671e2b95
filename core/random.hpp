// swh's random draws, defined here rather than by the standard library: std::mt19937_64's
// sequence is fixed by the C++ standard, but its distributions (normal, uniform_int) are not, so
// a seed gave a different utterance on another standard library. Every draw here is a stated
// function of the generator's 64-bit outputs.
//
//   Random random = Random::stream(seed, context_index);  // independent of other streams
//   std::size_t i = random.below(candidates);             // uniform in [0, candidates)
//   double z = random.normal();                           // standard normal
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

namespace swh {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Stream `index` of `seed`: its own generator, seeded by SplitMix64 of both, so that streams
  // of one seed share no positions (seeds 1…N reused per context made every context's N plans
  // pick alike).
  static Random stream(std::uint64_t seed, std::uint64_t index);

  std::uint64_t next() { return engine_(); }
  // Uniform in [0, 1): the top 53 bits of one output.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [0, n), n > 0, without modulo bias (outputs past the last whole multiple of n
  // are drawn again).
  std::uint64_t below(std::uint64_t n);
  // Standard normal by Marsaglia's polar method; the second value of a pair is kept for the
  // next call.
  double normal();

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// SplitMix64's output function (Steele, Lea & Flood 2014): mixes a 64-bit value.
std::uint64_t splitmix64(std::uint64_t value);

}  // namespace swh
