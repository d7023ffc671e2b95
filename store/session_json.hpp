// A session and its status, and the store's check, as JSON: what `swh session create | list |
// status --json` and `swh store check --json` print.
//
//   nlohmann::json j = session_status(store, "day1");   // {session, lines[takes[streams]]...}
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "store/catalog_capture.hpp"
#include "store/catalog_sessions.hpp"
#include "store/session.hpp"
#include "store/store.hpp"

namespace swh::store {

void to_json(nlohmann::json& json, const SessionRecord& session);
void to_json(nlohmann::json& json, const StreamStatus& stream);
void to_json(nlohmann::json& json, const TakeStatus& take);
void to_json(nlohmann::json& json, const LineStatus& line);
void to_json(nlohmann::json& json, const SessionStatus& status);
void to_json(nlohmann::json& json, const StoreProblem& problem);
// {sound, objects, streams, takes, problems[], explained[]}
void to_json(nlohmann::json& json, const StoreCheck& check);
// {camera, kind, address, device_id, device, settings}
void to_json(nlohmann::json& json, const CameraRecord& camera);
// {take, started_at, stopped_at, lost_frames, report}: the take named by its folder
void to_json(nlohmann::json& json, const CaptureTakeRecord& take);

}  // namespace swh::store
