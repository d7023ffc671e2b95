// Unbounded path counting on the phrasal network.
#include "author/path_count.hpp"

#include <set>

#include "swh/error.hpp"

namespace swh::author {

BigCount::BigCount(std::uint64_t value) {
  while (value > 0) {
    limbs_.push_back(value % kBase);
    value /= kBase;
  }
}

void BigCount::trim() {
  while (!limbs_.empty() && limbs_.back() == 0) limbs_.pop_back();
}

BigCount& BigCount::operator+=(const BigCount& other) {
  if (limbs_.size() < other.limbs_.size()) limbs_.resize(other.limbs_.size(), 0);
  std::uint64_t carry = 0;
  for (std::size_t i = 0; i < limbs_.size(); ++i) {
    std::uint64_t sum = limbs_[i] + carry + (i < other.limbs_.size() ? other.limbs_[i] : 0);
    carry = sum >= kBase ? 1 : 0;
    limbs_[i] = sum - carry * kBase;
    if (carry == 0 && i >= other.limbs_.size()) break;
  }
  if (carry) limbs_.push_back(carry);
  return *this;
}

BigCount& BigCount::operator-=(const BigCount& other) {
  std::uint64_t borrow = 0;
  for (std::size_t i = 0; i < limbs_.size(); ++i) {
    std::uint64_t subtract = borrow + (i < other.limbs_.size() ? other.limbs_[i] : 0);
    if (limbs_[i] >= subtract) {
      limbs_[i] -= subtract;
      borrow = 0;
    } else {
      limbs_[i] = limbs_[i] + kBase - subtract;
      borrow = 1;
    }
  }
  trim();
  return *this;
}

std::strong_ordering operator<=>(const BigCount& a, const BigCount& b) {
  if (a.limbs_.size() != b.limbs_.size()) return a.limbs_.size() <=> b.limbs_.size();
  for (std::size_t i = a.limbs_.size(); i-- > 0;) {
    if (a.limbs_[i] != b.limbs_[i]) return a.limbs_[i] <=> b.limbs_[i];
  }
  return std::strong_ordering::equal;
}

bool BigCount::fits_u64() const {
  return limbs_.size() < 2 || (limbs_.size() == 2 && limbs_[1] < 18);  // 18·10^18 < 2^64
}

std::uint64_t BigCount::to_u64() const {
  std::uint64_t value = 0;
  for (std::size_t i = limbs_.size(); i-- > 0;) value = value * kBase + limbs_[i];
  return value;
}

double BigCount::to_double() const {
  double value = 0;
  for (std::size_t i = limbs_.size(); i-- > 0;)
    value = value * static_cast<double>(kBase) + static_cast<double>(limbs_[i]);
  return value;
}

std::string BigCount::to_string() const {
  if (limbs_.empty()) return "0";
  std::string text = std::to_string(limbs_.back());
  for (std::size_t i = limbs_.size() - 1; i-- > 0;) {
    std::string limb = std::to_string(limbs_[i]);
    text += std::string(18 - limb.size(), '0') + limb;
  }
  return text;
}

BigCount BigCount::parse(std::string_view digits) {
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos) {
    throw Error(Errc::parse_error, "'" + std::string(digits) + "' is not a whole number", {},
                "write decimal digits only");
  }
  BigCount value;
  for (std::size_t end = digits.size(); end > 0;) {
    std::size_t begin = end >= 18 ? end - 18 : 0;
    value.limbs_.push_back(std::stoull(std::string(digits.substr(begin, end - begin))));
    end = begin;
  }
  value.trim();
  return value;
}

BigCount BigCount::random_below(std::mt19937_64& rng) const {
  // Rejection sampling over the limbs, the top one drawn up to its own value: fewer than two
  // draws on average.
  BigCount draw;
  do {
    draw.limbs_.assign(limbs_.size(), 0);
    for (std::size_t i = 0; i < limbs_.size(); ++i) {
      std::uint64_t bound = i + 1 == limbs_.size() ? limbs_[i] + 1 : kBase;
      std::uint64_t limit = UINT64_MAX - UINT64_MAX % bound;
      std::uint64_t r;
      do r = rng();
      while (r >= limit);
      draw.limbs_[i] = r % bound;
    }
    draw.trim();
  } while (!(draw < *this));
  return draw;
}

std::vector<BigCount> paths_to_final(const Network& network, const std::vector<char>& allowed) {
  std::vector<BigCount> count(static_cast<std::size_t>(network.state_count));
  count[static_cast<std::size_t>(network.final)] = BigCount(1);
  // States are numbered in topological order: count from the last.
  for (int s = network.state_count - 1; s >= 0; --s) {
    if (s == network.final) continue;
    BigCount total;
    for (int e : network.out_edges[static_cast<std::size_t>(s)]) {
      if (!allowed.empty() && !allowed[static_cast<std::size_t>(e)]) continue;
      total += count[static_cast<std::size_t>(network.edges[static_cast<std::size_t>(e)].to)];
    }
    count[static_cast<std::size_t>(s)] = std::move(total);
  }
  return count;
}

NetworkCounts count_network(const Network& network) {
  NetworkCounts counts;
  counts.utterances = paths_to_final(network)[static_cast<std::size_t>(network.start)];
  counts.states = static_cast<std::size_t>(network.state_count);
  std::set<std::string> contents;
  for (const Edge& e : network.edges) {
    if (e.empty()) {
      ++counts.empty_edges;
    } else {
      ++counts.phrases;
      contents.insert(e.content_key);
    }
  }
  counts.contents = contents.size();
  return counts;
}

}  // namespace swh::author
