// Praat TextGrids: written in the long format and read back; the short format; UTF-16 with and
// without a byte-order mark; errors with the line.
#include "formats/textgrid.hpp"

#include <gtest/gtest.h>

#include "formats/eaf.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

TextGrid sample() {
  TextGrid g;
  g.end_s = 2.5;
  g.tiers.push_back({"words", false, {{0.5, 1.0, "hello"}, {1.25, 2.0, "\"quoted\" wörld"}}, {}});
  g.tiers.push_back({"peaks", true, {}, {{0.75, "H*"}, {1.5, "proposed 0.8"}}});
  return g;
}

TEST(TextGrid, LongFormatRoundTrip) {
  std::string text = textgrid_text(sample());
  TextGrid back = parse_textgrid(text, "t.TextGrid");
  EXPECT_DOUBLE_EQ(back.end_s, 2.5);
  ASSERT_EQ(back.tiers.size(), 2u);
  const TextGridTier* words = back.tier("words");
  ASSERT_NE(words, nullptr);
  // Gaps are filled: empty 0–0.5, hello, empty 1.0–1.25, the second word, empty to the end.
  ASSERT_EQ(words->intervals.size(), 5u);
  EXPECT_EQ(words->intervals[1].text, "hello");
  EXPECT_EQ(words->intervals[3].text, "\"quoted\" wörld");
  EXPECT_DOUBLE_EQ(words->intervals[4].end_s, 2.5);
  ASSERT_TRUE(back.tier("peaks")->is_points);
  EXPECT_EQ(back.tier("peaks")->points[1].mark, "proposed 0.8");
}

TEST(TextGrid, ShortFormat) {
  const char* text =
      "File type = \"ooTextFile\"\nObject class = "
      "\"TextGrid\"\n\n0\n3\n<exists>\n1\n\"IntervalTier\"\n\"words\"\n0\n3\n2\n"
      "0\n1.5\n\"she\"\n1.5\n3\n\"\"\n";
  TextGrid g = parse_textgrid(text, "short.TextGrid");
  ASSERT_EQ(g.tiers.size(), 1u);
  EXPECT_EQ(g.tiers[0].intervals[0].text, "she");
  EXPECT_DOUBLE_EQ(g.tiers[0].intervals[1].start_s, 1.5);
}

std::string utf16(const std::string& ascii_or_utf8, bool big_endian, bool bom) {
  std::string out;
  auto unit = [&](char16_t u) {
    char hi = static_cast<char>(u >> 8), lo = static_cast<char>(u & 0xFF);
    out += big_endian ? std::string{hi, lo} : std::string{lo, hi};
  };
  if (bom) unit(0xFEFF);
  for (std::size_t i = 0; i < ascii_or_utf8.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(ascii_or_utf8[i]);
    if (c < 0x80) {
      unit(c);
    } else {  // two-byte UTF-8 sequences are enough for this test
      unit(static_cast<char16_t>(((c & 0x1F) << 6) |
                                 (static_cast<unsigned char>(ascii_or_utf8[++i]) & 0x3F)));
    }
  }
  return out;
}

TEST(TextGrid, Utf16WithAndWithoutMark) {
  std::string text = textgrid_text(sample());
  for (bool big : {false, true}) {
    for (bool bom : {true, false}) {
      TextGrid g = parse_textgrid(utf16(text, big, bom), "u16.TextGrid");
      EXPECT_EQ(g.tier("words")->intervals[3].text, "\"quoted\" wörld") << big << bom;
    }
  }
}

TEST(TextGrid, ErrorsNameTheLine) {
  try {
    parse_textgrid(
        "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n3\n<exists>\n1\n\"Tier\"\n",
        "bad.TextGrid");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_EQ(e.where().line, 7);
  }
  EXPECT_THROW(parse_textgrid("File type = \"ooTextFile\"\nObject class = \"Pitch\"\n", "p"),
               Error);
  EXPECT_THROW(parse_textgrid("", "empty"), Error);
}

// What Praat never writes, found by fuzzing: times outside the grid, intervals out of order,
// infinite times. Refused, so that what swh reads it can also write and read again.
TEST(TextGrid, ImpossibleTimesAreRefused) {
  auto grid = [](const std::string& body) {
    return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n2\n<exists>\n1\n" + body;
  };
  const std::string fine = grid("\"IntervalTier\"\n\"w\"\n0\n2\n2\n0\n1\n\"a\"\n1\n2\n\"b\"\n");
  EXPECT_EQ(parse_textgrid(fine, "fine").tiers[0].intervals.size(), 2u);
  for (const std::string& bad :
       {grid("\"IntervalTier\"\n\"w\"\n0\n2\n1\n0\n3\n\"past the end\"\n"),
        grid("\"IntervalTier\"\n\"w\"\n0\n2\n2\n0\n1.5\n\"a\"\n1\n2\n\"overlaps\"\n"),
        grid("\"TextTier\"\n\"p\"\n0\n2\n1\n-1\n\"before the start\"\n"),
        grid("\"TextTier\"\n\"p\"\n0\n2\n1\n1e999\n\"infinite\"\n")}) {
    try {
      parse_textgrid(bad, "bad.TextGrid");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Errc::parse_error);
      EXPECT_TRUE(e.where().line.has_value());
    }
  }
}

// Labels from anywhere (a marker name in Latin-1, a control character pasted in) are written as
// text Praat reads back, and the EAF writer's XML stays well-formed: libxml2 reads it again.
TEST(TextGrid, Windows1252IsReadWithAWarning) {
  std::string text = textgrid_text(sample());
  text.replace(text.find("hello"), 5, "h\xe9llo");  // as a Windows program wrote it
  const TextGrid grid = parse_textgrid(text, "cp1252.TextGrid");
  EXPECT_EQ(grid.tier("words")->intervals[1].text, "héllo");
  ASSERT_EQ(grid.warnings.size(), 1u);
  EXPECT_NE(grid.warnings[0].find("Windows-1252"), std::string::npos) << grid.warnings[0];
  EXPECT_TRUE(parse_textgrid(textgrid_text(sample()), "t.TextGrid").warnings.empty());
}

TEST(TextGrid, WritersNeverWriteWhatTheirFormatsForbid) {
  TextGrid g;
  g.end_s = 1;
  g.tiers.push_back({"words", false, {{0.1, 0.5, std::string("M\xfcller\x01 \x1b[1m", 12)}}, {}});
  const TextGrid back = parse_textgrid(textgrid_text(g), "t.TextGrid");
  EXPECT_EQ(back.tiers[0].intervals[1].text, "Müller\xEF\xBF\xBD \xEF\xBF\xBD[1m");

  EafDocument d;
  d.author = "ana\x02";
  d.tiers.push_back({"words", "default", "", "", {{"a1", 0, 500, "M\xfcller \x07 <b>&", "", ""}}});
  d.linguistic_types = {{"default", "", true}};
  const EafDocument read = parse_eaf(eaf_text(d), "t.eaf");
  ASSERT_NE(read.tier("words"), nullptr);
  EXPECT_EQ(read.tier("words")->annotations[0].value, "Müller \xEF\xBF\xBD <b>&");
}

}  // namespace
}  // namespace swh::formats
