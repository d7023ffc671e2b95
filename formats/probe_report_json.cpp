#include "formats/probe_report_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::formats {

void to_json(nlohmann::json& json, const ProbeStream& stream) {
  json = {{"kind", stream.kind},         {"rate_hz", stream.rate_hz},
          {"frames", stream.frames},     {"duration_s", stream.duration_s},
          {"channels", stream.channels}, {"names", stream.names},
          {"detail", stream.detail}};
}

void to_json(nlohmann::json& json, const ProbeReport& report) {
  json = {{"path", report.path},       {"format", report.format},
          {"streams", report.streams}, {"timecode_source", report.timecode_source},
          {"notes", report.notes},     {"warnings", report.warnings}};
  json["start_timecode"] =
      report.start_timecode ? nlohmann::json(*report.start_timecode) : nlohmann::json(nullptr);
}

}  // namespace swh::formats
