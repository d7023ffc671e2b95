// Synthetic speech: a script line spoken with pauses at its breaks, an accent per phrase, word
// and phone times that match the audio, and renditions that differ but repeat for a seed.
#include "simulate/speech.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "swh/error.hpp"

namespace swh::simulate {
namespace {

const std::vector<std::vector<std::string>> kLine = {{"on", "that", "run"},
                                                     {"you", "still", "were", "too", "quick"},
                                                     {"to", "grab", "the", "board"}};

double rms(const std::vector<float>& s, double from_s, double to_s) {
  std::size_t a = static_cast<std::size_t>(from_s * 48000),
              b = std::min(s.size(), static_cast<std::size_t>(to_s * 48000));
  double sum = 0;
  for (std::size_t i = a; i < b; ++i) sum += static_cast<double>(s[i]) * s[i];
  return b > a ? std::sqrt(sum / static_cast<double>(b - a)) : 0;
}

TEST(Speech, SpeaksTheLineWithItsPhrasesAndAccents) {
  SpeechRendition take = speak_line(kLine, SpeechStyle{});
  EXPECT_EQ(take.sample_rate, 48000);
  ASSERT_EQ(take.words.size(), 12u);
  ASSERT_EQ(take.phrases.size(), 3u);
  EXPECT_GT(take.duration_s(), 2.5);
  EXPECT_LT(take.duration_s(), 8.0);
  for (std::size_t w = 0; w < take.words.size(); ++w) {
    EXPECT_LT(take.words[w].start_s, take.words[w].end_s) << take.words[w].text;
    if (w > 0) {
      EXPECT_LE(take.words[w - 1].end_s, take.words[w].start_s + 1e-9) << take.words[w].text;
    }
    // Every word is heard: the audio under it is far from silent.
    EXPECT_GT(rms(take.samples, take.words[w].start_s, take.words[w].end_s), 0.01)
        << take.words[w].text;
  }
  // The accent falls on the last content word of each phrase.
  EXPECT_EQ(take.words[static_cast<std::size_t>(take.phrases[0].accent_word)].text, "run");
  EXPECT_EQ(take.words[static_cast<std::size_t>(take.phrases[1].accent_word)].text, "quick");
  EXPECT_EQ(take.words[static_cast<std::size_t>(take.phrases[2].accent_word)].text, "board");
  // At each break there is a pause about as long as asked for, and it is quiet.
  for (std::size_t p = 1; p < take.phrases.size(); ++p) {
    double gap = take.phrases[p].start_s - take.phrases[p - 1].end_s;
    EXPECT_GT(gap, 0.25) << "break " << p;
    EXPECT_LT(rms(take.samples, take.phrases[p - 1].end_s + 0.05, take.phrases[p].start_s - 0.05),
              0.005)
        << "break " << p;
  }
  for (const SpokenPhone& phone : take.phones) {
    const SpokenWord& word = take.words[static_cast<std::size_t>(phone.word)];
    EXPECT_GE(phone.start_s, word.start_s - 1e-9) << phone.phone << " of " << word.text;
    EXPECT_LE(phone.end_s, word.end_s + 1e-9) << phone.phone << " of " << word.text;
  }
  EXPECT_GE(take.phones.size(), 30u);
}

TEST(Speech, RenditionsDifferAndRepeatForASeed) {
  SpeechStyle a = vary_style(7, 0), b = vary_style(7, 1);
  EXPECT_FALSE(a.words_per_minute == b.words_per_minute && a.pitch == b.pitch &&
               a.break_ms == b.break_ms);
  SpeechRendition first = speak_line(kLine, a);
  SpeechRendition again = speak_line(kLine, vary_style(7, 0));
  EXPECT_EQ(first.samples, again.samples) << "deterministic for a seed";
  SpeechRendition other = speak_line(kLine, b);
  EXPECT_NE(first.samples.size(), other.samples.size());
}

TEST(Speech, AccentPositionAndEmptyLines) {
  EXPECT_EQ(accent_position({"you", "waited", "too", "long"}), 3);
  EXPECT_EQ(accent_position({"to", "jump", "off"}), 1);
  EXPECT_EQ(accent_position({"you", "still"}), 1) << "only function words: the last word";
  EXPECT_THROW(speak_line({}, SpeechStyle{}), Error);
}

}  // namespace
}  // namespace swh::simulate
