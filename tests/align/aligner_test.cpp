// Forced alignment on real speech: TIMIT's hand-labelled sentence, the pocketsphinx test
// utterances, the simulator's espeak-ng takes against their exact phone times; misreadings
// flagged; words missing from the dictionary pronounced by espeak-ng.
#include "align/aligner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "align/evaluate.hpp"
#include "align/normalise.hpp"
#include "align/pronouncer.hpp"
#include "core/file.hpp"
#include "formats/audio.hpp"
#include "support/simulated_session.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

namespace fs = std::filesystem;

const std::string kLibrivox = "/usr/share/pocketsphinx/test/data/librivox";

Aligner& aligner() {
  static Aligner shared;  // the model loads once per test program
  return shared;
}

std::vector<std::string> tokens_of(const std::string& text) {
  std::vector<std::string> words;
  for (const AlignedToken& t : alignment_tokens(text)) words.push_back(t.token);
  return words;
}

Alignment align_file(const std::string& path, const std::string& text, int channel = 0) {
  formats::AudioInfo info = formats::read_audio_info(path);
  return aligner().align(formats::read_audio_channel(path, channel), info.sample_rate,
                         tokens_of(text));
}

std::vector<TimedLabel> labels(const Alignment& a) {
  std::vector<TimedLabel> out;
  for (const AlignedWord& w : a.words) out.push_back({w.token, w.start_s, w.end_s});
  return out;
}

std::map<std::string, std::string> librivox_transcripts() {
  std::map<std::string, std::string> out;
  std::istringstream in(read_file(kLibrivox + "/transcription"));
  for (std::string line; std::getline(in, line);) {
    std::size_t open = line.rfind('('), close = line.rfind(')');
    std::string text = line.substr(0, open);
    text = text.substr(text.find("<s>") + 3);
    text = text.substr(0, text.find("</s>"));
    out[line.substr(open + 1, close - open - 1)] = text;
  }
  return out;
}

TEST(Aligner, TimitSentenceAgainstHandLabels) {
  const std::string dir = SWH_SHARED_FIXTURES "/speech/timit-fvmh0";
  if (!fs::exists(dir)) GTEST_SKIP() << "../shared/fixtures is absent: skipped";
  Alignment a =
      align_file(dir + "/sa1.wav", "She had your dark suit in greasy wash water all year.");
  ASSERT_EQ(a.words.size(), 11u);
  EXPECT_FALSE(a.suspect) << a.mismatch;
  BoundaryErrors e = compare_boundaries(read_timit_labels(dir + "/sa1.wrd"), labels(a));
  EXPECT_EQ(e.words, 11u);
  // This sentence's figures (bench/align_bench.cpp reports them): 72.7% within 25 ms, median
  // 6.9 ms; the reduced "your" (Y ER) is what brings "had your dark" within 10 ms.
  EXPECT_GE(e.within_25ms, 0.7);
  EXPECT_LE(e.median_ms, 15);
  EXPECT_EQ(a.words[2].pronunciation, "Y ER");
  // Every word has its phones, in order and inside it.
  for (const AlignedWord& w : a.words) {
    ASSERT_FALSE(w.phones.empty()) << w.token;
    EXPECT_DOUBLE_EQ(w.phones.front().start_s, w.start_s);
    EXPECT_DOUBLE_EQ(w.phones.back().end_s, w.end_s);
    for (std::size_t i = 1; i < w.phones.size(); ++i)
      EXPECT_GE(w.phones[i].start_s, w.phones[i - 1].end_s - 1e-9);
  }
}

TEST(Aligner, PocketsphinxTestUtterancesFitTheirTranscripts) {
  if (!fs::exists(kLibrivox)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  for (const auto& [id, text] : librivox_transcripts()) {
    Alignment a = align_file(kLibrivox + "/" + id + ".wav", text);
    EXPECT_EQ(a.words.size(), tokens_of(text).size()) << id;
    EXPECT_FALSE(a.suspect) << id << ": mismatch " << a.mismatch;
    EXPECT_LT(a.mismatch, 10) << id;
    EXPECT_GT(a.words.front().start_s, 0.05) << id << ": the leading pause is not a word";
  }
}

TEST(Aligner, MisreadingsAreFlaggedWithTheWord) {
  if (!fs::exists(kLibrivox)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  const std::string file = kLibrivox + "/sense_and_sensibility_01_austen_64kb-0880.wav";
  Alignment right = align_file(file, "he was not an ill disposed young man");
  EXPECT_FALSE(right.suspect);
  Alignment one_word = align_file(file, "he was not an ill disposed old man");
  ASSERT_TRUE(one_word.suspect);
  ASSERT_FALSE(one_word.suspect_words.empty());
  EXPECT_EQ(one_word.words[one_word.suspect_words.front()].token, "old");
  // Another utterance's text altogether: refused or flagged, never taken.
  try {
    Alignment other = align_file(file, "ten of clubs");
    EXPECT_TRUE(other.suspect) << other.mismatch;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error);
  }
}

TEST(Aligner, SimulatedTakesAgainstTheirPhoneTimes) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  const std::string& session = swh::testing::simulated_session();
  std::vector<BoundaryErrors> refined_parts, frame_parts;
  AlignOptions unrefined;
  unrefined.refine = false;
  for (const auto& entry : fs::directory_iterator(session)) {
    if (!entry.is_directory()) continue;
    nlohmann::json truth = nlohmann::json::parse(read_file((entry.path() / "truth.json").string()));
    std::string text;
    std::vector<TimedLabel> gold;
    for (const nlohmann::json& w : truth["words"]) {
      text += w["text"].get<std::string>() + " ";
      gold.push_back({w["text"], w["start_s"], w["end_s"]});
    }
    const std::string wav =
        (entry.path() / truth["streams"]["audio"]["file"].get<std::string>()).string();
    Alignment a = align_file(wav, text);
    EXPECT_FALSE(a.suspect) << entry.path() << " mismatch " << a.mismatch;
    for (const AlignedWord& w : a.words)
      EXPECT_FALSE(w.phones.empty()) << entry.path() << " " << w.token;
    refined_parts.push_back(compare_boundaries(gold, labels(a)));
    const int rate = formats::read_audio_info(wav).sample_rate;
    frame_parts.push_back(
        compare_boundaries(gold, labels(aligner().align(formats::read_audio_channel(wav, 0), rate,
                                                        tokens_of(text), unrefined))));
  }
  BoundaryErrors refined = pool(refined_parts), frames = pool(frame_parts);
  ASSERT_GT(refined.words, 30u);
  EXPECT_EQ(refined.unmatched, 0u);
  // espeak-ng is far from the voices the model was trained on; see bench/align_bench.cpp.
  EXPECT_GE(refined.within_50ms, 0.7);
  EXPECT_LE(refined.median_ms, 25);
  // The refinement of edges next to pauses is kept because it helps.
  EXPECT_GT(refined.within_25ms, frames.within_25ms);
  EXPECT_LT(refined.median_ms, frames.median_ms);
}

// The simulated session's takes one after another as one recording (25 s), with their words in
// order, `copies` times over; copy k at `gain_per_copy` to the power k.
struct Recording {
  std::vector<float> samples;
  int rate = 0;
  std::string text;
  std::vector<TimedLabel> gold;
};

Recording session_takes_in_a_row(int copies, float gain_per_copy = 1) {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(swh::testing::simulated_session()))
    if (entry.is_directory()) folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  Recording r;
  float gain = 1;
  for (int copy = 0; copy < copies; ++copy, gain *= gain_per_copy) {
    for (const fs::path& folder : folders) {
      nlohmann::json truth = nlohmann::json::parse(read_file((folder / "truth.json").string()));
      const std::string wav =
          (folder / truth["streams"]["audio"]["file"].get<std::string>()).string();
      r.rate = formats::read_audio_info(wav).sample_rate;
      const double offset = static_cast<double>(r.samples.size()) / r.rate;
      for (float x : formats::read_audio_channel(wav, 0)) r.samples.push_back(gain * x);
      for (const nlohmann::json& w : truth["words"]) {
        r.text += w["text"].get<std::string>() + " ";
        r.gold.push_back(
            {w["text"], offset + w["start_s"].get<double>(), offset + w["end_s"].get<double>()});
      }
    }
  }
  return r;
}

TEST(Aligner, SeveralTakesInOneRecordingAlignAsOne) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  const Recording r = session_takes_in_a_row(1);
  Alignment a = aligner().align(r.samples, r.rate, tokens_of(r.text));
  ASSERT_EQ(a.words.size(), r.gold.size());
  EXPECT_TRUE(a.cuts_s.empty()) << "under 30 s: aligned whole";
  EXPECT_FALSE(a.suspect) << a.mismatch;
  BoundaryErrors e = compare_boundaries(r.gold, labels(a));
  EXPECT_GE(e.within_50ms, 0.7);
  EXPECT_LE(e.median_ms, 30);
}

double worst_ms(const BoundaryErrors& e) {
  return 1000 * *std::max_element(e.errors_s.begin(), e.errors_s.end());
}

TEST(Aligner, LongTakeIsAlignedPieceByPieceBetweenPauses) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  // 50 s whose level falls by 3 dB after 25 s, as when a performer turns from the microphone,
  // and in whose middle the performer said three words other than the script's.
  const Recording r = session_takes_in_a_row(2, 0.7f);
  std::vector<std::string> words = tokens_of(r.text);
  std::set<std::size_t> misread;
  for (std::size_t i = words.size() / 2; misread.size() < 3; i += 4) {
    words[i] = "elephant";
    misread.insert(i);
  }
  Alignment pieces = aligner().align(r.samples, r.rate, words);
  ASSERT_EQ(pieces.words.size(), r.gold.size());
  ASSERT_GE(pieces.cuts_s.size(), 2u);
  for (double cut : pieces.cuts_s) {
    // Every cut falls in a pause: no word of the truth spans it.
    for (const TimedLabel& g : r.gold)
      EXPECT_FALSE(g.start_s < cut && cut < g.end_s) << "cut at " << cut << " inside " << g.label;
  }
  for (std::size_t i = 0; i < words.size(); ++i) EXPECT_EQ(pieces.words[i].token, words[i]);
  EXPECT_TRUE(pieces.suspect);
  ASSERT_FALSE(pieces.suspect_words.empty());
  for (std::size_t i : pieces.suspect_words) EXPECT_TRUE(misread.count(i)) << words[i];

  AlignOptions whole_take;
  whole_take.piece_s = 1000;
  Alignment whole = aligner().align(r.samples, r.rate, words, whole_take);
  ASSERT_TRUE(whole.cuts_s.empty());
  const BoundaryErrors by_piece = compare_boundaries(r.gold, labels(pieces));
  const BoundaryErrors at_once = compare_boundaries(r.gold, labels(whole));
  std::printf(
      "long take: by piece %.1f%% within 25 ms, median %.1f ms, worst %.0f ms; "
      "whole %.1f%%, %.1f ms, worst %.0f ms\n",
      100 * by_piece.within_25ms, by_piece.median_ms, worst_ms(by_piece), 100 * at_once.within_25ms,
      at_once.median_ms, worst_ms(at_once));
  EXPECT_GE(by_piece.within_50ms, 0.8);
  EXPECT_LE(by_piece.median_ms, 20);
  // The misreading disturbs its own piece only, and the pieces are as good as one pass.
  EXPECT_LT(worst_ms(by_piece), 250);
  EXPECT_GE(by_piece.within_25ms, at_once.within_25ms - 0.03);
}

TEST(Aligner, UnknownWordsArePronouncedByEspeak) {
  EXPECT_EQ(cmu_phones_of_espeak("'aI"), (std::vector<std::string>{"AY"}));
  EXPECT_EQ(cmu_phones_of_espeak("A@"), (std::vector<std::string>{"AA", "R"}));
  Pronunciation p = espeak_pronunciation("blorptastic");
  EXPECT_EQ(p.phones.substr(0, 4), "B L ");
  EXPECT_TRUE(p.unmapped.empty()) << p.espeak;
  // The aligner adds it to the dictionary and reports it.
  EXPECT_EQ(aligner().pronunciation("blorptastic"), p.phones);
  EXPECT_EQ(aligner().pronunciation("hello"), "HH AH L OW");
}

TEST(Aligner, LexicalStressOfAWord) {
  EXPECT_EQ(stressed_vowel("waited"), 0);
  EXPECT_EQ(stressed_vowel("potato"), 1);
  EXPECT_EQ(stressed_vowel("remember"), 1);
  EXPECT_EQ(stressed_vowel("long"), 0) << "espeak-ng's O2 is a vowel";
  EXPECT_EQ(stressed_vowel("understand"), 2);
  EXPECT_TRUE(is_cmu_vowel("EY1"));
  EXPECT_FALSE(is_cmu_vowel("T"));
}

// The folders of senone scores this process's aligners have (in /dev/shm or TMPDIR).
std::vector<fs::path> score_folders() {
  const std::string prefix = "swh-align-" + std::to_string(::getpid()) + "-";
  std::vector<fs::path> out;
  for (const fs::path& dir : {fs::path("/dev/shm"), fs::temp_directory_path()}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().filename().string().starts_with(prefix)) out.push_back(entry.path());
  }
  return out;
}

TEST(Aligner, SenoneScoresAreTemporary) {
  if (!fs::exists(kLibrivox)) GTEST_SKIP() << "pocketsphinx-testdata is absent: skipped";
  const std::vector<fs::path> before = score_folders();
  {
    Aligner own;
    const std::string wav = kLibrivox + "/sense_and_sensibility_01_austen_64kb-0870.wav";
    formats::AudioInfo info = formats::read_audio_info(wav);
    const std::vector<float> samples = formats::read_audio_channel(wav, 0);
    const std::vector<std::string> words =
        tokens_of(librivox_transcripts()["sense_and_sensibility_01_austen_64kb-0870"]);
    for (int take = 0; take < 3; ++take)
      EXPECT_FALSE(own.align(samples, info.sample_rate, words).suspect);
    EXPECT_TRUE(own.fit(samples, info.sample_rate, {words}).front().has_value());
    std::vector<fs::path> now = score_folders();
    ASSERT_EQ(now.size(), before.size() + 1);
    std::size_t files = 0;
    for (const fs::path& folder : now) {
      if (std::find(before.begin(), before.end(), folder) != before.end()) continue;
      for (const auto& entry : fs::recursive_directory_iterator(folder))
        files += entry.is_regular_file();
    }
    EXPECT_LE(files, 2u) << "scores of earlier takes are left behind";
  }
  EXPECT_EQ(score_folders().size(), before.size()) << "the aligner leaves its scores behind";
}

TEST(Aligner, NeedsAWritableTemporaryFolder) {
  const char* saved = std::getenv("TMPDIR");
  const std::string restore = saved ? saved : "";
  ::setenv("TMPDIR", "/proc/version/not-a-folder", 1);
  try {
    Aligner refused;
    ADD_FAILURE() << "made an aligner without a temporary folder";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::io_error);
    EXPECT_NE(e.hint().find("TMPDIR"), std::string::npos) << e.hint();
  }
  if (saved)
    ::setenv("TMPDIR", restore.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
}

TEST(Aligner, RefusesEmptyInput) {
  std::vector<float> silence(16000, 0.0f);
  EXPECT_THROW(aligner().align(silence, 16000, {}), Error);
  EXPECT_THROW(aligner().align({}, 16000, {"hello"}), Error);
}

TEST(Aligner, ResamplesWithoutDelay) {
  // A click at 0.5 s at 48 kHz stays at 0.5 s at 16 kHz.
  std::vector<float> x(48000, 0.0f);
  x[24000] = 1.0f;
  std::vector<float> y = resample_to_16k(x, 48000);
  EXPECT_NEAR(static_cast<double>(y.size()), 16000, 2);
  std::size_t peak = static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin());
  EXPECT_NEAR(static_cast<double>(peak), 8000, 1);
}

}  // namespace
}  // namespace swh::align
