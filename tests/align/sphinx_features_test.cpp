// swh's features for the pocketsphinx model (align/sphinx_features.hpp) against sphinxbase's
// own front end, run here on pocketsphinx-testdata's LibriVox readings with the model's
// feat.params (noise and silence removal off): the same frames, the same cepstra, the padded
// last frame included.
#include "align/sphinx_features.hpp"

#include <gtest/gtest.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/cmd_ln.h>
#include <sphinxbase/fe.h>

#include <cmath>
#include <filesystem>

#include "formats/audio.hpp"
#include "support/real_speech.hpp"

namespace swh::align {
namespace {

const char* kReadings = "/usr/share/pocketsphinx/test/data/librivox";

// sphinxbase's cepstra, its last frame the zero-padded one fe_end_utt gives.
std::vector<Cepstrum> sphinxbase_cepstra(const std::vector<std::int16_t>& x) {
  cmd_ln_t* config =
      cmd_ln_init(nullptr, fe_get_args(), TRUE, "-samprate", "16000", "-lowerf", "130", "-upperf",
                  "6800", "-nfilt", "25", "-transform", "dct", "-lifter", "22", "-remove_noise",
                  "no", "-remove_silence", "no", nullptr);
  fe_t* fe = fe_init_auto_r(config);
  fe_start_utt(fe);
  std::size_t left = x.size();
  int32 frames = 0;
  fe_process_frames(fe, nullptr, &left, nullptr, &frames, nullptr);
  mfcc_t** cep = static_cast<mfcc_t**>(
      ckd_calloc_2d(static_cast<std::size_t>(frames) + 1, 13, sizeof(mfcc_t)));
  const int16* p = x.data();
  left = x.size();
  fe_process_frames(fe, &p, &left, cep, &frames, nullptr);
  int32 last = 0;
  fe_end_utt(fe, cep[frames], &last);
  std::vector<Cepstrum> out(static_cast<std::size_t>(frames + last));
  for (std::size_t t = 0; t < out.size(); ++t)
    for (std::size_t i = 0; i < 13; ++i) out[t][i] = cep[t][i];
  ckd_free_2d(cep);
  fe_free(fe);
  cmd_ln_free_r(config);
  return out;
}

TEST(SphinxFeatures, TheCepstraAreSphinxbases) {
  if (!std::filesystem::exists(kReadings))
    GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  std::size_t readings = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kReadings)) {
    if (entry.path().extension() != ".wav") continue;
    const std::vector<std::int16_t> x = swh::testing::pcm16_of(entry.path().string());
    const std::vector<Cepstrum> ours = sphinx_cepstra(x), theirs = sphinxbase_cepstra(x);
    ASSERT_EQ(ours.size(), theirs.size()) << entry.path();
    double worst = 0;
    for (std::size_t t = 0; t < ours.size(); ++t)
      for (std::size_t i = 0; i < 13; ++i)
        worst = std::max(worst, static_cast<double>(std::abs(ours[t][i] - theirs[t][i])));
    // float against double arithmetic: 6e-5 at most on these readings.
    EXPECT_LT(worst, 1e-3) << entry.path() << ": the largest difference of any cepstrum";
    ++readings;
  }
  EXPECT_GE(readings, 3u);
}

TEST(SphinxFeatures, DeltasOfMeanNormalisedCepstra) {
  std::vector<Cepstrum> c(7);
  for (std::size_t t = 0; t < c.size(); ++t)
    for (std::size_t i = 0; i < 13; ++i)
      c[t][i] = static_cast<float>(t * t) + static_cast<float>(i);
  const std::vector<SphinxFeature> f = sphinx_features(c);
  ASSERT_EQ(f.size(), 7u);
  // The mean of t² over 0..6 is 13; every coefficient loses its own mean.
  EXPECT_FLOAT_EQ(f[3][0], 9 - 13.0f);
  EXPECT_FLOAT_EQ(f[3][5], 9 - 13.0f);
  EXPECT_FLOAT_EQ(f[3][13], 25 - 1.0f) << "c[t+2] - c[t-2]";
  EXPECT_FLOAT_EQ(f[3][26], (36 - 4.0f) - (16 - 0.0f)) << "(c[t+3] - c[t-1]) - (c[t+1] - c[t-3])";
  EXPECT_FLOAT_EQ(f[0][13], 4 - 0.0f) << "the first frame repeated before the start";
  EXPECT_FLOAT_EQ(f[6][13], 36 - 16.0f) << "the last frame repeated past the end";
  EXPECT_TRUE(sphinx_features({}).empty());
}

}  // namespace
}  // namespace swh::align
