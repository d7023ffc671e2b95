// Kinds and their one name table: every name found back, unknown names refused with the list,
// and JSON writing names, never numbers.
#include "swh/enum_names.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/stream_kind.hpp"
#include "swh/gesture_class.hpp"

namespace swh {
namespace {

TEST(EnumNames, EveryNameFindsItsValueBack) {
  for (std::size_t i = 0; i < kStreamKindNames.names().size(); ++i) {
    const StreamKind kind = static_cast<StreamKind>(i);
    EXPECT_EQ(kStreamKindNames.find(kStreamKindNames[kind]), kind);
  }
  EXPECT_EQ(kStreamKindNames[StreamKind::markers], "markers");
  EXPECT_FALSE(kStreamKindNames.find("Audio")) << "names are exact";
  EXPECT_FALSE(kStreamKindNames.find(""));
}

TEST(EnumNames, AnUnknownNameIsRefusedWithTheNamesThereAre) {
  try {
    kGestureClassNames.parse("beat", ErrorPosition::of("units.sqlite"));
    FAIL() << "parsed a class there is not";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error);
    const std::string text = e.what();
    EXPECT_NE(text.find("'beat' is not a gesture class"), std::string::npos) << text;
    EXPECT_NE(text.find("units.sqlite"), std::string::npos) << text;
    EXPECT_NE(text.find("descriptive, expressive"), std::string::npos) << text;
  }
}

TEST(EnumNames, JsonWritesTheName) {
  const nlohmann::json j = {{"kind", StreamKind::video}, {"class", GestureClass::expressive}};
  EXPECT_EQ(j.dump(), R"({"class":"expressive","kind":"video"})");
  EXPECT_EQ(gesture_class_name(std::nullopt), "");
}

}  // namespace
}  // namespace swh
