// A session and its status as JSON: what `swh session create | list | status --json` print.
//
//   nlohmann::json j = session_status(store, "day1");   // {session, lines[takes[streams]]...}
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "store/catalog_sessions.hpp"
#include "store/session.hpp"

namespace swh::store {

void to_json(nlohmann::json& json, const SessionRecord& session);
void to_json(nlohmann::json& json, const StreamStatus& stream);
void to_json(nlohmann::json& json, const TakeStatus& take);
void to_json(nlohmann::json& json, const LineStatus& line);
void to_json(nlohmann::json& json, const SessionStatus& status);

}  // namespace swh::store
