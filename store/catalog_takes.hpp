// The catalog's takes with their versions, operator marks and ingest warnings (tables takes,
// take_marks, take_warnings).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/catalog_part.hpp"
#include "store/take_mark.hpp"

namespace swh::store {

struct TakeRecord {
  std::int64_t id = 0;
  std::int64_t session_id = 0;
  int line = 0, take = 0;
  int version = 1;     // a different file under the same take name makes a new version
  std::string name;    // "L003 T02"
  std::string source;  // the folder or files it was ingested from
  std::string ingested_at;
};

struct MarkRecord {
  TakeMark mark = TakeMark::unmarked;
  std::string note;
  std::string operator_name;
  std::string at;
};

class TakeTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  std::int64_t add(const TakeRecord& take);
  // Every version of every take of a session, by line, take and version.
  std::vector<TakeRecord> all(std::int64_t session_id);
  std::optional<TakeRecord> latest(std::int64_t session_id, int line, int take);
  // The latest version of each take of a session, by line and take.
  std::vector<TakeRecord> latest_versions(std::int64_t session_id);

  // Marks are history: the latest is the take's mark.
  void add_mark(std::int64_t take_id, const MarkRecord& mark);
  std::optional<MarkRecord> latest_mark(std::int64_t take_id);

  void add_warning(std::int64_t take_id, const std::string& text);
  std::vector<std::string> warnings(std::int64_t take_id);
  void clear_warnings(std::int64_t take_id);
};

}  // namespace swh::store
