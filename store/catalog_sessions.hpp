// The catalog's sessions and their script lines (tables sessions, script_lines).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/catalog_part.hpp"

namespace swh::store {

struct SessionRecord {
  std::int64_t id = 0;
  std::string name;
  std::string date;  // yyyy-mm-dd
  std::string performer;
  std::string grammar_path;
  std::string grammar_sha256;
  std::string script_sha256;  // of the script's text, so a changed script is noticed
  std::string timecode_rate;  // the session's timecode rate, "25", "29.97df"
  // The time of day at which the motion-capture system's frame 0 fell (its frame numbers then
  // place each C3D on the timeline); empty when unknown.
  std::string mocap_origin;
  std::string drop_folder;  // where the recorders deliver takes, watched by swh-ingestd
  std::string created_at;
  int renditions = 1;  // the options the script was written with
  std::uint64_t seed = 1;
};

struct ScriptLineRecord {
  int line = 0;
  std::string line_id;  // the script's identifier of the line
  std::string text;
  std::string edges;  // JSON array of the line's network edge ids, in order
};

class SessionTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  std::int64_t add(const SessionRecord& session, const std::vector<ScriptLineRecord>& lines);
  std::optional<SessionRecord> find(const std::string& name);
  std::vector<SessionRecord> all();  // by name
  std::vector<ScriptLineRecord> lines(std::int64_t session_id);
  std::optional<ScriptLineRecord> line(std::int64_t session_id, int line);
};

}  // namespace swh::store
