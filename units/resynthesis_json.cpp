#include "units/resynthesis_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::units {

void to_json(nlohmann::json& json, const TakeResynthesis& take) {
  json = {{"session", take.session},
          {"take", take.take},
          {"phrases", take.phrases},
          {"joint_error_m", take.joint_error_m},
          {"spectral_distance_db", take.spectral_distance_db},
          {"worst_stroke_offset_s", take.worst_stroke_offset_s},
          {"worst_phrase", take.worst_phrase},
          {"note", take.note}};
}

void to_json(nlohmann::json& json, const ResynthesisReport& report) {
  json = {{"checked", report.checked}, {"skipped", report.skipped}, {"takes", report.takes}};
}

}  // namespace swh::units
