// Text from other labs' files: UTF-8 passes, Latin-1 and Windows-1252 become the characters the
// lab typed, nothing reaches JSON or markup that cannot be written there.
#include "core/text_encoding.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/json_text.hpp"
#include "core/text.hpp"
#include "swh/error.hpp"

namespace swh {
namespace {

TEST(TextEncoding, Utf8AsItIs) {
  for (const char* text : {"", "LWRA", "Müller", "日本語", "😀 ok", "a\tb\nc"}) {
    EXPECT_TRUE(is_utf8(text)) << text;
    EXPECT_EQ(text_as_utf8(text), text);
  }
}

TEST(TextEncoding, WhatIsNotUtf8) {
  EXPECT_EQ(first_non_utf8_byte("M\xfcller"), 1u);         // Latin-1 ü
  EXPECT_EQ(first_non_utf8_byte("ok\xc3"), 2u);            // cut short
  EXPECT_EQ(first_non_utf8_byte("\xc0\xaf"), 0u);          // overlong '/'
  EXPECT_EQ(first_non_utf8_byte("x\xed\xa0\x80"), 1u);     // a surrogate
  EXPECT_EQ(first_non_utf8_byte("\xf4\x90\x80\x80"), 0u);  // past U+10FFFF
  EXPECT_EQ(first_non_utf8_byte("\xff"), 0u);
}

TEST(TextEncoding, Windows1252) {
  EXPECT_EQ(text_as_utf8("M\xfcller"), "Müller");
  EXPECT_EQ(text_as_utf8("Fran\xe7ois \x80 5 \x93quoted\x94"), "François € 5 “quoted”");
  // Its unassigned bytes never become C1 controls a terminal would obey.
  EXPECT_EQ(windows1252_to_utf8("\x81\x9d"), "\xEF\xBF\xBD\xEF\xBF\xBD");
  for (int b = 0; b < 256; ++b) {
    const std::string one(1, static_cast<char>(b));
    EXPECT_TRUE(is_utf8(windows1252_to_utf8(one))) << b;
  }
}

TEST(TextEncoding, MostlyUtf8KeepsItsUtf8AndReadsTheRestAsWindows1252) {
  EXPECT_EQ(mostly_utf8_to_utf8("日本 M\xfcller \x80"), "日本 Müller €");
  EXPECT_EQ(mostly_utf8_to_utf8("Müller"), "Müller");
  EXPECT_EQ(mostly_utf8_to_utf8("cut \xe6\x97"), "cut æ—");  // a sequence cut short
  for (int b = 0; b < 256; ++b) {
    const std::string two = "\xc3" + std::string(1, static_cast<char>(b));
    EXPECT_TRUE(is_utf8(mostly_utf8_to_utf8(two))) << b;
  }
}

TEST(TextEncoding, FileTextDecoderNamesTheFieldsAndOffsets) {
  FileTextDecoder text;
  EXPECT_EQ(text.decode("LWRA", "POINT:LABELS[1]", 100), "LWRA");
  EXPECT_FALSE(text.warning());
  EXPECT_EQ(text.decode("M\xfcller", "SUBJECTS:NAMES[1]", 200), "Müller");
  EXPECT_EQ(text.non_utf8_fields(), 1u);
  const std::string w = *text.warning();
  EXPECT_NE(w.find("SUBJECTS:NAMES[1] at byte 201"), std::string::npos) << w;
  EXPECT_NE(w.find("Windows-1252"), std::string::npos) << w;
  EXPECT_NE(w.find("Müller"), std::string::npos) << w;
}

TEST(TextEncoding, MarkupSafe) {
  EXPECT_EQ(markup_safe_text("a\tb\nc\r"), "a\tb\nc\r");
  EXPECT_EQ(markup_safe_text(std::string("a\0b\x1b[31m", 8)),
            "a\xEF\xBF\xBD"
            "b\xEF\xBF\xBD[31m");
  EXPECT_EQ(markup_safe_text("\xEF\xBF\xBE"), "\xEF\xBF\xBD");
  EXPECT_EQ(escape_markup("<M\xfcller & \x01>"), "&lt;Müller &amp; \xEF\xBF\xBD&gt;");
}

TEST(TextEncoding, ErrorsAndJsonAreAlwaysWritable) {
  const Error e(Errc::format_error, "found 'M\xfcller'", ErrorPosition::of("take\xe9.c3d"),
                "rename \xff");
  EXPECT_TRUE(is_utf8(e.what()));
  EXPECT_TRUE(is_utf8(e.message()));
  EXPECT_TRUE(is_utf8(e.where().source));
  EXPECT_NE(std::string(e.what()).find("Müller"), std::string::npos);
  // A string that slipped past decoding still writes, its bad byte replaced.
  EXPECT_EQ(json_text(nlohmann::json{{"label", "M\xfcller"}}), "{\"label\":\"M\xEF\xBF\xBDller\"}");
}

}  // namespace
}  // namespace swh
