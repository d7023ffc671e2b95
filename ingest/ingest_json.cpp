#include "ingest/ingest_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::ingest {

void to_json(nlohmann::json& json, TakeChange change) {
  json = kTakeChangeNames[change];
}

void to_json(nlohmann::json& json, const StreamPlacement& placement) {
  json = {{"offset_s", placement.offset_s},     {"drift", placement.drift},
          {"confidence", placement.confidence}, {"method", placement.method},
          {"flagged", placement.flagged},       {"note", placement.note}};
  json["time_of_day_s"] =
      placement.time_of_day_s ? nlohmann::json(*placement.time_of_day_s) : nlohmann::json(nullptr);
}

void to_json(nlohmann::json& json, const IngestedStream& stream) {
  json = {{"kind", stream.kind}, {"file", stream.file_name},    {"sha256", stream.sha256},
          {"size", stream.size}, {"new_file", stream.new_file}, {"sync", stream.placement}};
}

void to_json(nlohmann::json& json, const IngestOutcome& outcome) {
  json = {{"session", outcome.session},   {"take", outcome.take_name},
          {"line", outcome.line},         {"take_number", outcome.take},
          {"version", outcome.version},   {"change", outcome.change},
          {"flagged", outcome.flagged},   {"streams", outcome.streams},
          {"warnings", outcome.warnings}, {"ignored", outcome.ignored}};
}

}  // namespace swh::ingest
