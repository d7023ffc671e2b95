// A plan as JSON, each phrase with the sound and motion chosen and where they were recorded:
// what `swh synth plan --json` prints.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "synth/plan.hpp"
#include "synth/unit_library.hpp"

namespace swh::synth {

// `library` is the one the plan was made from: it names the units' origins.
nlohmann::json plan_json(const UnitLibrary& library, const UtterancePlan& plan);

}  // namespace swh::synth
