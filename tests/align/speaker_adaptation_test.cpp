// A speaker's transform of the model's means (align/speaker_adaptation.hpp) learnt from real
// readings: the same speech then fits the text better; nothing learnt is no change; and the
// network the aligner searches (align/hmm_network.hpp) has the copies its contexts need.
#include "align/speaker_adaptation.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "align/aligner.hpp"
#include "align/hmm_network.hpp"
#include "align/normalise.hpp"
#include "formats/audio.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

namespace fs = std::filesystem;
const std::string kReading =
    "/usr/share/pocketsphinx/test/data/librivox/sense_and_sensibility_01_austen_64kb-0880.wav";

TEST(SpeakerAdaptation, TheVoiceLearntFitsItsSpeechBetter) {
  if (!fs::exists(kReading)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  Aligner aligner;
  const std::vector<float> x = formats::read_audio_channel(kReading, 0);
  const int rate = formats::read_audio_info(kReading).sample_rate;
  std::vector<std::string> words;
  for (const AlignedToken& t : alignment_tokens("he was not an ill disposed young man"))
    words.push_back(t.token);
  AlignOptions as_is;
  as_is.adapt = false;
  as_is.check = false;
  SpeakerFrames frames(aligner.model());
  const Alignment before = aligner.align(x, rate, words, as_is, nullptr, &frames);
  EXPECT_EQ(frames.size(), static_cast<std::size_t>(before.frames));
  const MeanTransform voice = frames.solve();
  ASSERT_FALSE(voice.identity());
  ASSERT_EQ(voice.codebook_shifts.size(), aligner.model().means.codebooks);
  const std::unique_ptr<SenoneScorer> adapted = aligner.voice(voice);
  const Alignment after = aligner.align(x, rate, words, as_is, adapted.get());
  EXPECT_GT(after.score, before.score) << "the text's path per frame, adapted and not";
  // Drawn hard enough to the identity, the means hardly move.
  const std::unique_ptr<SenoneScorer> held = aligner.voice(frames.solve(1e9, 0));
  EXPECT_NEAR(aligner.align(x, rate, words, as_is, held.get()).score, before.score, 0.05);
}

TEST(SpeakerAdaptation, NoFramesIsNoChange) {
  if (!fs::exists(std::string(kPocketsphinxEnUs) + "/mdef"))
    GTEST_SKIP() << "pocketsphinx-en-us is absent: skipped";
  const AcousticModel model = read_acoustic_model(kPocketsphinxEnUs);
  SpeakerFrames none(model);
  none.add({}, -1);
  EXPECT_EQ(none.size(), 0u);
  EXPECT_TRUE(none.solve().identity());
  const float mean[13] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
  float out[13];
  MeanTransform{}.apply(0, 0, mean, out);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(out[i], mean[i]);
}

TEST(HmmNetwork, AOnePhoneWordHasACopyForEveryPairOfContexts) {
  if (!fs::exists(std::string(kPocketsphinxEnUs) + "/mdef"))
    GTEST_SKIP() << "pocketsphinx-en-us is absent: skipped";
  const AcousticModel model = read_acoustic_model(kPocketsphinxEnUs);
  // "see a cat": "a" (AH, or EY) between IY and K, or a pause on either side.
  const HmmNetwork n = forced_network(model, {{{"S", "IY"}}, {{"AH"}, {"EY"}}, {{"K", "AE", "T"}}});
  std::set<std::pair<int, int>> contexts;
  std::size_t copies = 0;
  for (const HmmNode& node : n.nodes) {
    if (node.kind != HmmNodeKind::word || node.word != 1) continue;
    ++copies;
    const PhoneHmm& phone = model.phones[static_cast<std::size_t>(node.phone)];
    contexts.insert({phone.left, phone.right});
  }
  // Two pronunciations × (IY or a pause before) × (K or a pause after).
  EXPECT_EQ(copies, 8u);
  EXPECT_TRUE(contexts.count({model.ci_phone("IY"), model.ci_phone("K")}));
  EXPECT_TRUE(contexts.count({model.silence, model.silence}));
  // Starting and ending: a pause, or the words themselves.
  EXPECT_FALSE(n.starts.empty());
  EXPECT_FALSE(n.ends.empty());
  EXPECT_THROW(forced_network(model, {{{"XX"}}}), Error);
  EXPECT_THROW(forced_network(model, {}), Error);
}

}  // namespace
}  // namespace swh::align
