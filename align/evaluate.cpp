// Boundary errors of an alignment against gold labels.
#include "align/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "align/alignment_json.hpp"
#include "core/file.hpp"
#include "core/text.hpp"
#include "formats/textgrid.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

bool is_silence(const std::string& label) {
  return label.empty() || label == "sil" || label == "sp" || label == "<sil>" || label == "h#" ||
         label == "pau" || label == "SIL";
}

void summarise(BoundaryErrors& e) {
  if (e.errors_s.empty()) return;
  std::vector<double> sorted = e.errors_s;
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(sorted.size());
  auto share = [&](double limit) {
    return static_cast<double>(std::count_if(sorted.begin(), sorted.end(),
                                             [&](double x) { return x <= limit + 1e-9; })) /
           n;
  };
  e.within_10ms = share(0.010);
  e.within_25ms = share(0.025);
  e.within_50ms = share(0.050);
  const std::size_t mid = sorted.size() / 2;
  e.median_ms = 1000 * (sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]));
  double sum = 0;
  for (double x : sorted) sum += x;
  e.mean_ms = 1000 * sum / n;
}

}  // namespace

std::vector<TimedLabel> read_timit_labels(const std::string& path, int sample_rate) {
  std::istringstream in(read_file(path));
  std::vector<TimedLabel> labels;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    long long start = 0, end = 0;
    std::string label;
    if (!(fields >> start >> end >> label) || end < start) {
      ErrorPosition where;
      where.source = path;
      where.line = number;
      throw Error(Errc::parse_error,
                  "expected \"start end label\" in samples, found \"" + line + "\"", where,
                  "TIMIT label files have one interval per line");
    }
    if (is_silence(label)) continue;
    labels.push_back(
        {label, static_cast<double>(start) / sample_rate, static_cast<double>(end) / sample_rate});
  }
  return labels;
}

std::vector<TimedLabel> tier_labels(const formats::TextGrid& grid, const std::string& tier) {
  const formats::TextGridTier* found = grid.tier(tier);
  if (!found) {
    std::string names;
    for (const formats::TextGridTier& t : grid.tiers) names += (names.empty() ? "" : ", ") + t.name;
    throw Error(Errc::not_found, "the TextGrid has no tier \"" + tier + "\"", {},
                "its tiers are: " + names);
  }
  std::vector<TimedLabel> labels;
  for (const formats::TextGridInterval& i : found->intervals)
    if (!is_silence(i.text)) labels.push_back({i.text, i.start_s, i.end_s});
  return labels;
}

std::vector<TimedLabel> read_labels(const std::string& path, const std::string& tier) {
  const std::string extension = ascii_lowercase(std::filesystem::path(path).extension().string());
  if (extension == ".wrd" || extension == ".phn") return read_timit_labels(path);
  if (extension == ".json") return alignment_json_labels(path);
  return tier_labels(formats::read_textgrid(path), tier);
}

BoundaryErrors compare_boundaries(const std::vector<TimedLabel>& gold,
                                  const std::vector<TimedLabel>& test) {
  // Pair the words by their texts (longest common subsequence), case and punctuation aside.
  const std::size_t n = gold.size(), m = test.size();
  std::vector<std::vector<int>> lcs(n + 1, std::vector<int>(m + 1, 0));
  auto same = [&](std::size_t i, std::size_t j) {
    return spoken_form(gold[i].label) == spoken_form(test[j].label);
  };
  for (std::size_t i = n; i-- > 0;)
    for (std::size_t j = m; j-- > 0;)
      lcs[i][j] = same(i, j) ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
  BoundaryErrors e;
  for (std::size_t i = 0, j = 0; i < n && j < m;) {
    if (same(i, j)) {
      e.errors_s.push_back(std::fabs(gold[i].start_s - test[j].start_s));
      e.errors_s.push_back(std::fabs(gold[i].end_s - test[j].end_s));
      ++e.words;
      ++i;
      ++j;
    } else if (lcs[i + 1][j] >= lcs[i][j + 1]) {
      ++i;
    } else {
      ++j;
    }
  }
  e.unmatched = n + m - 2 * e.words;
  summarise(e);
  return e;
}

BoundaryErrors pool(const std::vector<BoundaryErrors>& parts) {
  BoundaryErrors all;
  for (const BoundaryErrors& p : parts) {
    all.words += p.words;
    all.unmatched += p.unmatched;
    all.errors_s.insert(all.errors_s.end(), p.errors_s.begin(), p.errors_s.end());
  }
  summarise(all);
  return all;
}

}  // namespace swh::align
