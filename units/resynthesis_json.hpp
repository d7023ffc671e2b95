// The check by resynthesis as JSON: what `swh validate --json` prints.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "units/resynthesis.hpp"

namespace swh::units {

void to_json(nlohmann::json& json, const TakeResynthesis& take);
// {checked, skipped, takes[...] worst first}
void to_json(nlohmann::json& json, const ResynthesisReport& report);

}  // namespace swh::units
