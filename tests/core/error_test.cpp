// Error messages carry where, what and what to do.
#include "swh/error.hpp"

#include <gtest/gtest.h>

namespace swh {
namespace {

TEST(Error, DescribesEveryPositionFieldPresent) {
  ErrorPosition where;
  where.source = "take3.c3d";
  where.byte_offset = 512;
  where.frame = 17;
  EXPECT_EQ(where.describe(), "take3.c3d: byte 512, frame 17");
  ErrorPosition text;
  text.source = "tutor.grammar";
  text.line = 4;
  text.column = 9;
  EXPECT_EQ(text.describe(), "tutor.grammar: line 4:9");
  ErrorPosition anonymous;
  anonymous.column = 3;
  EXPECT_EQ(anonymous.describe(), "column 3");
  EXPECT_EQ(ErrorPosition{}.describe(), "");
}

TEST(Error, WhatJoinsPositionMessageAndHint) {
  ErrorPosition where;
  where.source = "a.wav";
  where.time_s = 1.5;
  Error e(Errc::format_error, "the data chunk is truncated", where, "re-copy the file");
  EXPECT_EQ(std::string(e.what()),
            "a.wav: 1.500 s: the data chunk is truncated (re-copy the file)");
  EXPECT_EQ(e.code(), Errc::format_error);
  EXPECT_STREQ(errc_name(e.code()), "format_error");
  EXPECT_EQ(std::string(Error(Errc::not_found, "no such take").what()), "no such take");
}

}  // namespace
}  // namespace swh
