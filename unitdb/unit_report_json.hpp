// The build's report (what it could not use) as JSON: what `swh db build | info --json` print.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "unitdb/unit_database.hpp"

namespace swh::unitdb {

// {kind, session, take, edge, detail}
void to_json(nlohmann::json& json, const UnitReportEntry& entry);

}  // namespace swh::unitdb
