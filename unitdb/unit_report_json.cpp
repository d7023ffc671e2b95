#include "unitdb/unit_report_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::unitdb {

void to_json(nlohmann::json& json, const UnitReportEntry& entry) {
  json = {{"kind", entry.kind},
          {"session", entry.session},
          {"take", entry.take},
          {"edge", entry.edge_id},
          {"detail", entry.detail}};
}

}  // namespace swh::unitdb
