// Application contexts: feature truthiness and literal comparison as grammar.md defines them.
#include "author/context.hpp"

#include <gtest/gtest.h>

#include "swh/error.hpp"

namespace swh::author {
namespace {

const char* kTutorContext = R"({"contrastive": true, "type": "action-error",
  "error-type": "early", "error-action": "grab", "info": "early-grab",
  "prev-info": "early-grab", "attempts": 3, "score": 0, "name": "", "flags": []})";

TEST(Context, TruthyAsGrammarMdSays) {
  Context cxt = Context::parse(kTutorContext, "tutor.json");
  EXPECT_TRUE(cxt.truthy("contrastive"));
  EXPECT_TRUE(cxt.truthy("type"));
  EXPECT_TRUE(cxt.truthy("attempts"));
  EXPECT_FALSE(cxt.truthy("score")) << "zero is falsy";
  EXPECT_FALSE(cxt.truthy("name")) << "the empty string is falsy";
  EXPECT_FALSE(cxt.truthy("flags"));
  EXPECT_FALSE(cxt.truthy("missing"));
  EXPECT_TRUE(cxt.has("score"));
  EXPECT_FALSE(cxt.has("missing"));
}

TEST(Context, EqualsComparesByType) {
  Context cxt = Context::parse(kTutorContext);
  EXPECT_TRUE(cxt.equals("type", "action-error"));
  EXPECT_FALSE(cxt.equals("type", "Action-Error")) << "strings compare exactly";
  EXPECT_TRUE(cxt.equals("attempts", "3"));
  EXPECT_TRUE(cxt.equals("attempts", "3.0"));
  EXPECT_FALSE(cxt.equals("attempts", "three"));
  EXPECT_TRUE(cxt.equals("contrastive", "true"));
  EXPECT_FALSE(cxt.equals("contrastive", "false"));
  EXPECT_FALSE(cxt.equals("missing", "anything")) << "a missing feature equals nothing";
}

TEST(Context, SyntaxErrorNamesLineAndColumn) {
  try {
    Context::parse("{\"type\": \"late\",\n  \"info\" 3}", "bad.json");
    FAIL() << "accepted invalid JSON";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::parse_error);
    EXPECT_EQ(e.where().source, "bad.json");
    ASSERT_TRUE(e.where().line.has_value());
    EXPECT_EQ(*e.where().line, 2);
    EXPECT_EQ(*e.where().column, 10) << e.what();
  }
}

TEST(Context, MustBeAnObject) {
  try {
    Context::parse("[1, 2]", "list.json");
    FAIL() << "accepted an array";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("array, not an object"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swh::author
