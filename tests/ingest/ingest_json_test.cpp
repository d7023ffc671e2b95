// An ingest's outcome as `swh ingest --json` prints it: kinds and changes by name, a placement
// without a time of day as null rather than as 0 (midnight).
#include "ingest/ingest_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace swh::ingest {
namespace {

TEST(IngestJson, KindsAndChangesByName) {
  IngestOutcome o;
  o.change = TakeChange::new_version;
  o.take_name = "L003_T02";
  IngestedStream& s = o.streams.emplace_back();
  s.kind = StreamKind::markers;
  s.placement.offset_s = 0.25;
  const nlohmann::json j = o;
  EXPECT_EQ(j["change"], "new version");
  EXPECT_EQ(j["take"], "L003_T02");
  EXPECT_EQ(j["streams"][0]["kind"], "markers");
  EXPECT_DOUBLE_EQ(j["streams"][0]["sync"]["offset_s"].get<double>(), 0.25);
  EXPECT_TRUE(j["streams"][0]["sync"]["time_of_day_s"].is_null());
  s.placement.time_of_day_s = 0;  // a take started at midnight
  EXPECT_EQ(nlohmann::json(o)["streams"][0]["sync"]["time_of_day_s"], 0);
}

}  // namespace
}  // namespace swh::ingest
