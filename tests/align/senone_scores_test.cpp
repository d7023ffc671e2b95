// swh's senone scores (align/senone_scores.hpp) against pocketsphinx's own, run here: on
// pocketsphinx-testdata's LibriVox readings pocketsphinx scores every senone of every frame
// (-compallsen yes, -topn 4) and writes the scores down (-senlogdir); swh computes them from its
// own features. Both are in pocketsphinx's units relative to the frame's best senone.
#include "align/senone_scores.hpp"

#include <gtest/gtest.h>
#include <pocketsphinx.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/file.hpp"
#include "formats/audio.hpp"
#include "support/real_speech.hpp"
#include "support/temp_folder.hpp"

namespace swh::align {
namespace {

namespace fs = std::filesystem;
const char* kReadings = "/usr/share/pocketsphinx/test/data/librivox";

// pocketsphinx's scores of every senone in every frame: [frame][senone], best 0, worse higher.
// The search (spotting one keyword) is there only because a decoder needs one: the cheapest.
std::vector<std::vector<std::int16_t>> pocketsphinx_scores(const std::vector<std::int16_t>& x,
                                                           const std::string& folder) {
  cmd_ln_t* config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", kPocketsphinxEnUs, "-dict",
                                 "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict",
                                 "-keyphrase", "oh", "-remove_noise", "no", "-remove_silence", "no",
                                 "-compallsen", "yes", "-topn", "4", "-senlogdir", folder.c_str(),
                                 "-pl_window", "0", "-logfn", "/dev/null", nullptr);
  ps_decoder_t* ps = ps_init(config);
  EXPECT_NE(ps, nullptr);
  ps_start_utt(ps);
  ps_process_raw(ps, x.data(), x.size(), FALSE, TRUE);
  ps_end_utt(ps);
  ps_free(ps);
  cmd_ln_free_r(config);
  std::vector<std::vector<std::int16_t>> out;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string bytes = read_file(entry.path().string());
    // An "s3" header, the byte-order word, then per frame a count and that many scores.
    std::size_t at = bytes.find("endhdr\n") + 7 + 4;
    while (at + 2 <= bytes.size()) {
      std::int16_t n = 0;
      std::memcpy(&n, bytes.data() + at, 2);
      at += 2;
      std::vector<std::int16_t> frame(static_cast<std::size_t>(n));
      std::memcpy(frame.data(), bytes.data() + at, frame.size() * 2);
      at += frame.size() * 2;
      out.push_back(std::move(frame));
    }
    fs::remove(entry.path());
  }
  return out;
}

class SenoneScoring : public swh::testing::TempFolderTest {};

TEST_F(SenoneScoring, TheScoresArePocketsphinxs) {
  if (!fs::exists(kReadings)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  const AcousticModel model = read_acoustic_model(kPocketsphinxEnUs);
  const SenoneScorer scorer(model);
  std::vector<int> all(model.senones);
  for (std::size_t s = 0; s < all.size(); ++s) all[s] = static_cast<int>(s);
  std::size_t readings = 0;
  for (const auto& entry : fs::directory_iterator(kReadings)) {
    if (entry.path().extension() != ".wav") continue;
    const std::vector<std::int16_t> x = swh::testing::pcm16_of(entry.path().string());
    const auto theirs = pocketsphinx_scores(x, path(""));
    const SenoneScores ours = scorer.score(sphinx_features(sphinx_cepstra(x)), all);
    ASSERT_EQ(ours.frames, theirs.size()) << entry.path();
    // Among the senones within 100 units of the best (the ones a search keeps), the
    // difference from pocketsphinx's integer arithmetic; and whether swh's best senone is
    // within 2 units of pocketsphinx's best (near ties fall either way).
    std::vector<double> differences;
    std::size_t same_best = 0;
    for (std::size_t t = 0; t < ours.frames; ++t) {
      ASSERT_EQ(theirs[t].size(), model.senones);
      const float* row = ours.row(t);
      const float best = *std::max_element(row, row + ours.columns);
      const std::size_t our_best =
          static_cast<std::size_t>(std::max_element(row, row + ours.columns) - row);
      if (theirs[t][our_best] <= 2) ++same_best;
      for (std::size_t s = 0; s < model.senones; ++s) {
        if (theirs[t][s] > 100) continue;
        const double mine = (best - row[s]) / kSphinxUnit;
        differences.push_back(std::abs(mine - theirs[t][s]));
      }
    }
    std::sort(differences.begin(), differences.end());
    const double median = differences[differences.size() / 2],
                 p99 = differences[differences.size() * 99 / 100];
    std::printf(
        "%s: %zu frames, best senone within 2 units in %zu; |difference| median %.2f, 99%% "
        "%.2f, worst %.2f units\n",
        entry.path().filename().c_str(), ours.frames, same_best, median, p99, differences.back());
    EXPECT_LT(median, 2.0) << entry.path();
    EXPECT_LT(p99, 8.0) << entry.path();
    EXPECT_GE(same_best * 100, ours.frames * 99) << entry.path();
    ++readings;
  }
  EXPECT_GE(readings, 3u);
}

}  // namespace
}  // namespace swh::align
