#include "ingest/captured_take.hpp"

#include <nlohmann/json.hpp>

namespace swh::ingest {

std::optional<std::string> capture_loss_warning(store::Catalog& catalog, std::int64_t session_id,
                                                int line, int take) {
  for (const store::CaptureTakeRecord& t : catalog.capture().takes(session_id)) {
    if (t.line != line || t.take != take || t.open()) continue;
    const nlohmann::json report = nlohmann::json::parse(t.report, nullptr, false);
    if (!report.is_object() || !report.value("lost_frames", false)) return std::nullopt;
    std::string what;
    const auto add = [&what](const std::string& part) {
      what += (what.empty() ? "" : "; ") + part;
    };
    if (report.value("restarted_mid_take", false))
      add("swh-captured was restarted mid-take, and the frames between its parts are missing");
    for (const nlohmann::json& c : report.value("cameras", nlohmann::json::array())) {
      const std::string name = c.value("camera", "a camera");
      const auto lost = c.value("frames_lost", std::int64_t{0});
      const auto incomplete = c.value("frames_incomplete", std::int64_t{0});
      if (lost > 0) add(name + " lost " + std::to_string(lost) + " frames");
      if (incomplete > 0) add(name + " has " + std::to_string(incomplete) + " incomplete frames");
      if (c.value("camera_lost", false)) add(name + " went away during the take");
      if (const std::string error = c.value("error", ""); !error.empty()) add(name + ": " + error);
    }
    return "recorded by swh-captured with losses (" + what + "); `swh capture status` lists them";
  }
  return std::nullopt;
}

}  // namespace swh::ingest
