// What an ingest did, as JSON: what `swh ingest --json` prints for each take.
//
//   nlohmann::json j = ingest_take(store, request);   // {session, take, change, streams[...]}
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "ingest/sync.hpp"
#include "ingest/take_ingest.hpp"

namespace swh::ingest {

// A change is its name (kTakeChangeNames), never its number.
void to_json(nlohmann::json& json, TakeChange change);
// time_of_day_s is null where the reference has no timecode.
void to_json(nlohmann::json& json, const StreamPlacement& placement);
void to_json(nlohmann::json& json, const IngestedStream& stream);
void to_json(nlohmann::json& json, const IngestOutcome& outcome);

}  // namespace swh::ingest
