// A simulated session's stages against its truth.
#include "simulate/session_score.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "simulate/truth.hpp"
#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::simulate {

double ErrorSpread::percentile_s(double p) const {
  if (errors_s.empty()) return 0;
  std::vector<double> sorted = errors_s;
  std::sort(sorted.begin(), sorted.end());
  const auto at = static_cast<std::size_t>(std::lround(p * static_cast<double>(sorted.size() - 1)));
  return sorted[std::min(at, sorted.size() - 1)];
}

double ErrorSpread::worst_s() const {
  return errors_s.empty() ? 0 : *std::max_element(errors_s.begin(), errors_s.end());
}

SessionScore score_session(store::Store& store, const std::string& session_name,
                           const std::string& simulated_folder) {
  store::Catalog& catalog = store.catalog();
  const store::SessionRecord session = store::require_session(store, session_name);
  if (!std::filesystem::is_directory(simulated_folder)) {
    throw Error(Errc::not_found, "there is no simulated session here",
                ErrorPosition::of(simulated_folder), "give the folder `swh simulate --out` wrote");
  }
  SessionScore score;
  for (const store::TakeRecord& take : catalog.takes().latest_versions(session.id)) {
    std::string truth_file;
    try {
      truth_file = truth_file_for(simulated_folder, take.name);
    } catch (const Error&) {
      ++score.takes_without_truth;
      continue;
    }
    ++score.takes;
    const TakeTruth truth = read_truth(truth_file);
    for (const store::StreamRecord& stream : catalog.streams().of_take(take.id)) {
      const auto placed = truth.streams.find(stream.kind);
      if (stream.kind == StreamKind::audio || placed == truth.streams.end()) continue;
      const std::optional<store::SyncRecord> sync = catalog.streams().sync(stream.id);
      if (!sync) continue;
      score.sync[std::string(kStreamKindNames[stream.kind])].errors_s.push_back(
          std::abs(sync->offset_s - placed->second.offset_s));
    }
    const std::vector<TruthWord>& words = truth.words;
    score.words += words.size();
    if (const std::optional<store::AlignmentRecord> alignment =
            catalog.alignments().latest(take.id)) {
      const std::vector<store::AlignedWordRecord> aligned =
          catalog.alignments().words(alignment->id);
      // The script's words in order: the aligner's and the simulator's are the same words
      // where the take was read as written.
      if (aligned.size() == words.size()) {
        for (std::size_t w = 0; w < aligned.size(); ++w) {
          ++score.words_aligned;
          score.word_boundaries.errors_s.push_back(std::abs(aligned[w].start_s - words[w].start_s));
          score.word_boundaries.errors_s.push_back(std::abs(aligned[w].end_s - words[w].end_s));
        }
      }
    }
    if (const std::optional<store::ProposalRunRecord> run = catalog.proposals().latest_run(take.id))
      score.proposals +=
          score_against_truth(catalog.proposals().of_run(run->id), truth_file, take.name);
  }
  return score;
}

}  // namespace swh::simulate
