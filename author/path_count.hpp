// Exact counts of paths through a phrasal network: utterances of a grammar, or of a context's
// lattice. Counted on the network by dynamic programming, never by enumeration, in unbounded
// integers, since a grammar of a few dozen phrases can say more than 2^64 things.
#pragma once

#include <compare>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "author/network.hpp"

namespace swh::author {

// A non-negative integer of any size, in base 10^18 limbs (least significant first).
class BigCount {
 public:
  BigCount() = default;
  explicit BigCount(std::uint64_t value);

  BigCount& operator+=(const BigCount& other);
  BigCount& operator-=(const BigCount& other);  // requires other <= *this
  friend bool operator==(const BigCount&, const BigCount&) = default;
  friend std::strong_ordering operator<=>(const BigCount& a, const BigCount& b);

  bool is_zero() const { return limbs_.empty(); }
  bool fits_u64() const;
  std::uint64_t to_u64() const;  // requires fits_u64()
  double to_double() const;
  std::string to_string() const;
  // Parses decimal digits; throws swh::Error (parse_error) on anything else.
  static BigCount parse(std::string_view digits);

  // Uniform in [0, *this), which must not be zero.
  BigCount random_below(std::mt19937_64& rng) const;

 private:
  static constexpr std::uint64_t kBase = 1000000000000000000ULL;
  void trim();
  std::vector<std::uint64_t> limbs_;
};

// Paths from each state to the final state using only the allowed edges (all when empty).
std::vector<BigCount> paths_to_final(const Network& network, const std::vector<char>& allowed = {});

struct NetworkCounts {
  BigCount utterances;      // complete paths
  std::size_t phrases = 0;  // non-empty edges
  std::size_t empty_edges = 0;
  std::size_t states = 0;
  std::size_t contents = 0;  // distinct content keys among the phrases
};

NetworkCounts count_network(const Network& network);

}  // namespace swh::author
