// A probe's report as JSON: what `swh probe --json` prints for each file.
//
//   nlohmann::json j = probe_by_header("take.c3d");   // {path, format, streams[], ...}
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "formats/header_probe.hpp"

namespace swh::formats {

void to_json(nlohmann::json& json, const ProbeStream& stream);
// start_timecode is null where the file has none (timecode_source says why).
void to_json(nlohmann::json& json, const ProbeReport& report);

}  // namespace swh::formats
