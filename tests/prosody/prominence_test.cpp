// Pitch-accent candidates: a made contour whose accent is known, the landmarks, rises that
// outlast their syllable, a phrase without voice, and real read speech (TIMIT sa1, its
// hand-labelled phones giving the vowels).
#include "prosody/prominence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "formats/audio.hpp"

namespace swh::prosody {
namespace {

// A 10 ms track over [0, 1.5) s whose f0 and loudness are given per time.
template <typename F0, typename Db>
std::pair<PitchTrack, IntensityTrack> contour(F0 f0, Db db) {
  PitchTrack pitch;
  IntensityTrack intensity;
  pitch.time_step_s = intensity.time_step_s = 0.01;
  for (int i = 0; i < 150; ++i) {
    const double t = 0.005 + 0.01 * i;
    const double hz = f0(t);
    pitch.frames.push_back({t, hz, hz > 0 ? 0.9 : 0});
    intensity.frames.push_back({t, db(t)});
  }
  return {pitch, intensity};
}

// Three syllables: 0.1–0.3, 0.5–0.7, 0.9–1.2 s. The middle one is the accent: its f0 rises
// into a peak and it is the loudest; the first starts higher, as declining phrases do.
TEST(Prominence, TheAccentedSyllableRanksFirst) {
  auto [pitch, intensity] = contour(
      [](double t) {
        if (t >= 0.1 && t < 0.3) return 130 - 20 * (t - 0.1);
        if (t >= 0.5 && t < 0.7) return 110 + 120 * (t - 0.5) - 400 * std::max(0.0, t - 0.6);
        if (t >= 0.9 && t < 1.2) return 100 - 30 * (t - 0.9);
        return 0.0;
      },
      [](double t) { return t >= 0.5 && t < 0.7 ? 74.0 : 68.0; });
  PhraseNuclei phrase{
      0.1, 1.2, {{0.1, 0.3, 0.3, 0, true}, {0.5, 0.7, 0.7, 1, true}, {0.9, 1.2, 1.2, 2, true}}};
  const std::vector<PhraseProminence> found = propose_prominence(pitch, intensity, {phrase});
  ASSERT_EQ(found.size(), 1u);
  const std::vector<AccentCandidate>& accents = found[0].accents;
  ASSERT_EQ(accents.size(), 3u);
  EXPECT_EQ(accents[0].word, 1u);
  EXPECT_NEAR(accents[0].time_s, 0.6, 0.011) << "at the f0 peak";
  EXPECT_EQ(accents[0].shape, AccentCandidate::Shape::peak);
  EXPECT_GT(accents[0].score, accents[1].score);
  // The first and last candidates in time are the landmarks, whatever their rank.
  for (const AccentCandidate& c : accents) {
    EXPECT_EQ(c.first, c.word == 0);
    EXPECT_EQ(c.last, c.word == 2);
  }
  // An unstressed vowel with the same contour scores less.
  phrase.nuclei[1].stressed = false;
  const AccentCandidate weaker = propose_prominence(pitch, intensity, {phrase})[0].accents[0];
  EXPECT_LT(weaker.word == 1 ? weaker.score : 0.0, accents[0].score);
}

TEST(Prominence, ARiseRunsOnToItsTop) {
  // The aligned vowel ends at 0.5 s; the voice rises on until 0.58 s (a continuation rise).
  auto [pitch, intensity] =
      contour([](double t) { return t >= 0.3 && t < 0.6 ? 100 + 100 * (t - 0.3) : 0.0; },
              [](double) { return 70.0; });
  const std::vector<PhraseProminence> found =
      propose_prominence(pitch, intensity, {{0.3, 0.6, {{0.3, 0.5, 0.5, 0, true}}}});
  ASSERT_EQ(found[0].accents.size(), 1u);
  EXPECT_EQ(found[0].accents[0].shape, AccentCandidate::Shape::rise);
  EXPECT_NEAR(found[0].accents[0].time_s, 0.595, 0.011);
  EXPECT_TRUE(found[0].accents[0].first && found[0].accents[0].last);
}

TEST(Prominence, APhraseWithoutVoiceHasNoCandidates) {
  auto [pitch, intensity] = contour([](double) { return 0.0; }, [](double) { return 40.0; });
  const std::vector<PhraseProminence> found = propose_prominence(
      pitch, intensity, {{0.1, 1.0, {{0.2, 0.4, 0.4, 0, true}}}, {0.2, 0.3, {}}});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_TRUE(found[0].accents.empty());
  EXPECT_TRUE(found[1].accents.empty());
}

TEST(Prominence, RealReadSpeech) {
  const std::string dir = SWH_SHARED_FIXTURES "/speech/timit-fvmh0";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << dir << " is absent: skipped";
  const std::vector<float> samples = formats::read_audio_channel(dir + "/sa1.wav", 0);
  const PitchTrack pitch = track_pitch(samples, 16000);
  const IntensityTrack intensity = track_intensity(samples, 16000);
  // Words and phones as TIMIT's labellers placed them (samples at 16 kHz).
  struct Label {
    double start, end;
    std::string text;
  };
  auto read = [](const std::string& path) {
    std::vector<Label> out;
    std::ifstream in(path);
    for (int a, b; in >> a >> b;) {
      std::string text;
      in >> text;
      out.push_back({a / 16000.0, b / 16000.0, text});
    }
    return out;
  };
  const std::vector<Label> words = read(dir + "/sa1.wrd"), phones = read(dir + "/sa1.phn");
  const std::set<std::string> vowels = {"iy", "ih", "eh", "ae", "aa", "ah", "ao",
                                        "uh", "uw", "ux", "er", "ax", "ix", "axr",
                                        "ey", "ay", "oy", "aw", "ow", "el"};
  PhraseNuclei phrase{words.front().start, words.back().end, {}};
  for (std::size_t w = 0; w < words.size(); ++w) {
    bool first_vowel = true;  // every word of sa1 is stressed on its first vowel
    for (const Label& p : phones) {
      if (!vowels.contains(p.text) || p.start < words[w].start || p.end > words[w].end) continue;
      phrase.nuclei.push_back({p.start, p.end, words[w].end, w, first_vowel});
      first_vowel = false;
    }
  }
  ASSERT_GE(phrase.nuclei.size(), 11u);
  const std::vector<AccentCandidate> accents =
      propose_prominence(pitch, intensity, {phrase})[0].accents;
  ASSERT_GE(accents.size(), 3u);
  // Read speech accents many words: the candidates cover most of sa1's content words, and
  // the function words it never accents ("she", "your", "in") are not among the best three.
  const std::set<std::string> content = {"dark", "suit", "greasy", "wash", "water", "year"};
  std::set<std::string> candidates;
  for (const AccentCandidate& c : accents) candidates.insert(words[c.word].text);
  std::size_t covered = 0;
  for (const std::string& w : content) covered += candidates.contains(w);
  EXPECT_GE(covered, 5u);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string& w = words[accents[i].word].text;
    EXPECT_TRUE(w != "she" && w != "your" && w != "in") << w;
  }
  std::size_t landmarks = 0;
  for (const AccentCandidate& c : accents) {
    landmarks += c.first + c.last;
    EXPECT_GE(c.score, 0);
    EXPECT_LE(c.score, 1);
    EXPECT_GE(c.time_s, words[c.word].start);
    EXPECT_LE(c.time_s, words[c.word].end + 0.15);
  }
  EXPECT_EQ(landmarks, 2u);
}

}  // namespace
}  // namespace swh::prosody
