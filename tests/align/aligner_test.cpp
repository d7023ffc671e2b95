// Forced alignment on real speech: TIMIT's hand-labelled sentence, the pocketsphinx test
// utterances, the simulator's espeak-ng takes against their exact phone times (with the voice
// learnt from the session's takes); misreadings flagged at their word with what was said; the
// calibration set of real read speech with one word changed, removed or added; words missing
// from the dictionary pronounced by espeak-ng.
#include "align/aligner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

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
const char* const kTimit = SWH_SHARED_FIXTURES "/speech/timit-fvmh0";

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
  // This sentence's figures (bench/align_bench.cpp reports them): 63.6% within 25 ms, median
  // 7.9 ms (68.2%, 6.9 ms adapted as if by 200 frames, which the simulated takes and the
  // misreadings like less); the reduced "your" (Y ER) brings "had your dark" within 10 ms.
  std::printf("TIMIT sa1: %.1f%% within 25 ms, median %.1f ms, mean %.1f ms\n", 100 * e.within_25ms,
              e.median_ms, e.mean_ms);
  EXPECT_GE(e.within_25ms, 0.6);
  EXPECT_LE(e.median_ms, 10);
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
  ASSERT_EQ(one_word.misreads.size(), 1u);
  EXPECT_EQ(one_word.misreads[0].kind, Misread::Kind::substituted);
  EXPECT_EQ(one_word.words[one_word.misreads[0].word].token, "old");
  // What was said: a word of the dictionary fitted to those frames, not the text's.
  EXPECT_FALSE(one_word.misreads[0].spoken.empty());
  EXPECT_NE(one_word.misreads[0].spoken, "old") << "heard " << one_word.misreads[0].heard;
  EXPECT_EQ(one_word.suspect_words, std::vector<std::size_t>{6});
  // Another utterance's text altogether: refused or flagged, never taken.
  try {
    Alignment other = align_file(file, "ten of clubs");
    EXPECT_TRUE(other.suspect) << other.mismatch;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error);
  }
}

// The simulated performer's voice, learnt from the session's takes as align_session does.
const SenoneScorer& simulated_voice() {
  static const std::unique_ptr<SenoneScorer> voice = [] {
    SpeakerFrames frames(aligner().model());
    AlignOptions first;
    first.check = false;
    for (const auto& entry : fs::directory_iterator(swh::testing::simulated_session())) {
      if (!entry.is_directory()) continue;
      nlohmann::json truth =
          nlohmann::json::parse(read_file((entry.path() / "truth.json").string()));
      const std::string wav =
          (entry.path() / truth["streams"]["audio"]["file"].get<std::string>()).string();
      aligner().align(formats::read_audio_channel(wav, 0),
                      formats::read_audio_info(wav).sample_rate,
                      tokens_of(truth["text"].get<std::string>()), first, nullptr, &frames);
    }
    return aligner().voice(frames.solve());
  }();
  return *voice;
}

TEST(Aligner, SimulatedTakesAgainstTheirPhoneTimes) {
  if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  std::vector<BoundaryErrors> refined_parts, frame_parts;
  AlignOptions unrefined;
  unrefined.refine = false;
  const SenoneScorer& voice = simulated_voice();
  for (const auto& entry : fs::directory_iterator(swh::testing::simulated_session())) {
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
    const int rate = formats::read_audio_info(wav).sample_rate;
    const std::vector<float> samples = formats::read_audio_channel(wav, 0);
    Alignment a = aligner().align(samples, rate, tokens_of(text), {}, &voice);
    EXPECT_FALSE(a.suspect) << entry.path() << " mismatch " << a.mismatch;
    for (const AlignedWord& w : a.words)
      EXPECT_FALSE(w.phones.empty()) << entry.path() << " " << w.token;
    refined_parts.push_back(compare_boundaries(gold, labels(a)));
    frame_parts.push_back(compare_boundaries(
        gold, labels(aligner().align(samples, rate, tokens_of(text), unrefined, &voice))));
  }
  BoundaryErrors refined = pool(refined_parts), frames = pool(frame_parts);
  ASSERT_GT(refined.words, 30u);
  EXPECT_EQ(refined.unmatched, 0u);
  // The voice learnt from the session's takes: 79.5% within 25 ms, median 13.0 ms (the
  // kitchen grammar's session: 84.0%, 9 ms against the pocketsphinx aligner's 73.9%, 13 ms;
  // bench/align_bench.cpp).
  std::printf("simulated takes: %.1f%% within 25 ms, median %.1f ms (%.1f%%, %.1f ms unrefined)\n",
              100 * refined.within_25ms, refined.median_ms, 100 * frames.within_25ms,
              frames.median_ms);
  EXPECT_GE(refined.within_25ms, 0.75);
  EXPECT_LE(refined.median_ms, 15);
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
  Alignment a = aligner().align(r.samples, r.rate, tokens_of(r.text), {}, &simulated_voice());
  ASSERT_EQ(a.words.size(), r.gold.size());
  EXPECT_FALSE(a.suspect) << a.mismatch;
  BoundaryErrors e = compare_boundaries(r.gold, labels(a));
  EXPECT_GE(e.within_50ms, 0.7);
  EXPECT_LE(e.median_ms, 30);
}

double worst_ms(const BoundaryErrors& e) {
  return 1000 * *std::max_element(e.errors_s.begin(), e.errors_s.end());
}

TEST(Aligner, LongTakeWithMisreadWordsIsAlignedWhole) {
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
  const Alignment a = aligner().align(r.samples, r.rate, words, {}, &simulated_voice());
  ASSERT_EQ(a.words.size(), r.gold.size());
  for (std::size_t i = 0; i < words.size(); ++i) EXPECT_EQ(a.words[i].token, words[i]);
  EXPECT_TRUE(a.suspect);
  std::set<std::size_t> flagged;
  for (const Misread& m : a.misreads) {
    EXPECT_EQ(m.kind, Misread::Kind::substituted) << words[m.word];
    EXPECT_NE(m.spoken, "elephant");
    flagged.insert(m.word);
  }
  EXPECT_EQ(flagged, misread);
  const BoundaryErrors e = compare_boundaries(r.gold, labels(a));
  std::printf("long take: %.1f%% within 25 ms, median %.1f ms, worst %.0f ms\n",
              100 * e.within_25ms, e.median_ms, worst_ms(e));
  EXPECT_GE(e.within_50ms, 0.85);
  EXPECT_LE(e.median_ms, 15);
  // The misreadings disturb their own words only.
  EXPECT_LT(worst_ms(e), 250);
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

// A real recording with its right text; `speaker`: readings by one speaker share it.
struct Reading {
  std::string name, speaker;
  std::vector<float> samples;
  int rate = 0;
  std::vector<std::string> words;
};

Reading reading(const std::string& wav, const std::string& text) {
  return {fs::path(wav).stem().string(), fs::path(wav).parent_path().filename().string(),
          formats::read_audio_channel(wav, 0), formats::read_audio_info(wav).sample_rate,
          tokens_of(text)};
}

std::vector<Reading> readings() {
  std::vector<Reading> out;
  if (fs::exists(kTimit))
    out.push_back(reading(std::string(kTimit) + "/sa1.wav",
                          "she had your dark suit in greasy wash water all year"));
  if (fs::exists(kLibrivox)) {
    std::istringstream in(read_file(kLibrivox + "/transcription"));
    for (std::string line; std::getline(in, line);) {
      const std::size_t open = line.rfind('('), close = line.rfind(')');
      std::string text = line.substr(0, open);
      text = text.substr(text.find("<s>") + 3);
      text = text.substr(0, text.find("</s>"));
      out.push_back(
          reading(kLibrivox + "/" + line.substr(open + 1, close - open - 1) + ".wav", text));
    }
  }
  return out;
}

// Whether a misreading was flagged at one of `at` (text word indexes).
bool flagged_at(const Alignment& a, std::initializer_list<std::size_t> at) {
  for (const Misread& m : a.misreads)
    for (const std::size_t i : at)
      if (m.word == i) return true;
  return false;
}

TEST(Aligner, MisreadingsOfRealReadSpeechAreFlaggedAtTheirWord) {
  const std::vector<Reading> all = readings();
  if (all.empty())
    GTEST_SKIP() << "no real read speech here (../shared, pocketsphinx-testdata): skipped";
  // A speaker of several readings is aligned with the voice learnt from their right texts, as a
  // session's performer is; a speaker of one, with the take's own adaptation.
  std::map<std::string, std::unique_ptr<SenoneScorer>> voices;
  std::map<std::string, std::unique_ptr<SpeakerFrames>> frames;
  std::map<std::string, int> readings_by;
  for (const Reading& r : all) ++readings_by[r.speaker];
  AlignOptions first;
  first.check = false;
  for (const Reading& r : all) {
    if (readings_by[r.speaker] < 2) continue;
    auto& f = frames[r.speaker];
    if (!f) f = std::make_unique<SpeakerFrames>(aligner().model());
    aligner().align(r.samples, r.rate, r.words, first, nullptr, f.get());
  }
  for (const auto& [speaker, f] : frames) voices[speaker] = aligner().voice(f->solve());
  const auto align = [&](const Reading& r, const std::vector<std::string>& words) {
    const auto v = voices.find(r.speaker);
    return aligner().align(r.samples, r.rate, words, {},
                           v == voices.end() ? nullptr : v->second.get());
  };
  const std::vector<std::string> others = {"table", "green", "river", "seven", "morning", "yellow"};
  std::size_t right_flagged = 0, tries = 0, substituted = 0, said_not_written = 0,
              written_not_said = 0, heard_right = 0;
  for (std::size_t n = 0; n < all.size(); ++n) {
    const Reading& r = all[n];
    const Alignment right = align(r, r.words);
    if (!right.misreads.empty()) {
      ++right_flagged;
      ADD_FAILURE() << r.name << ": its right text flagged at word " << right.misreads[0].word;
    }
    const std::size_t last = r.words.size() - 1;
    for (const std::size_t k : {std::size_t{0}, last / 2, last}) {
      // The same word for the same reading and place, whichever other readings are here.
      const std::string& other = others[(r.name.size() + r.words[k].size() + k) % others.size()];
      ++tries;
      std::vector<std::string> words = r.words;
      words[k] = other;
      const Alignment a = align(r, words);
      const bool s = flagged_at(a, {k});
      substituted += s;
      for (const Misread& m : a.misreads) heard_right += m.word == k && m.spoken == r.words[k];
      words = r.words;
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(k));
      const bool i = flagged_at(align(r, words), {k, k - 1});
      said_not_written += i;
      words = r.words;
      words.insert(words.begin() + static_cast<std::ptrdiff_t>(k), other);
      const bool d = flagged_at(align(r, words), {k});
      written_not_said += d;
      if (!s || !i || !d)
        std::printf("%s word %zu: %s%s%s\n", r.name.c_str(), k, s ? "" : "substitution missed ",
                    i ? "" : "spoken word missed ", d ? "" : "unspoken word missed");
    }
  }
  std::printf(
      "%zu readings: right texts flagged %zu; at the right word: substitutions %zu/%zu, "
      "words said the text lacks %zu/%zu, words in the text not said %zu/%zu; the word said "
      "found for %zu of the substitutions\n",
      all.size(), right_flagged, substituted, tries, said_not_written, tries, written_not_said,
      tries, heard_right);
  EXPECT_EQ(right_flagged, 0u);
  // Measured with TIMIT and LibriVox: 15, 18 and 17 of 18 (the misses at a first or last
  // word), the word said found for 6 of the substitutions (the others mostly a word that
  // sounds alike: "see" for "she"); LibriVox alone: 13, 15 and 15 of 15. Issue 25's target of
  // 95% is not yet met at the ends of an utterance.
  EXPECT_GE(heard_right * 100, tries * 25);
  EXPECT_GE(substituted * 100, tries * 80);
  EXPECT_GE(said_not_written * 100, tries * 95);
  EXPECT_GE(written_not_said * 100, tries * 90);
}

TEST(Aligner, AlignsTheSameEveryTimeAndFitsItsText) {
  const std::vector<Reading> all = readings();
  if (all.empty()) GTEST_SKIP() << "no real read speech here: skipped";
  const Reading& r = all.back();
  const Alignment first = aligner().align(r.samples, r.rate, r.words);
  const Alignment again = aligner().align(r.samples, r.rate, r.words);
  ASSERT_EQ(again.words.size(), first.words.size());
  for (std::size_t i = 0; i < first.words.size(); ++i) {
    EXPECT_EQ(again.words[i].start_s, first.words[i].start_s);
    EXPECT_EQ(again.words[i].end_s, first.words[i].end_s);
  }
  EXPECT_EQ(again.score, first.score);
  const std::vector<std::string> other = {"seven", "green", "tables"};
  const auto fits = aligner().fit(r.samples, r.rate, {r.words, other});
  ASSERT_TRUE(fits[0].has_value());
  if (fits[1]) {
    EXPECT_LT(*fits[1], *fits[0]) << "another text fits worse";
  }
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
