// The catalog's record of files: the store's objects by checksum, the delivered files already
// ingested, and the journal of ingests in progress (tables objects, source_files,
// pending_ingests).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/catalog_part.hpp"

namespace swh::store {

struct ObjectRecord {
  std::string sha256;
  std::int64_t size = 0;
  std::string path;  // relative to the store
};

struct SourceRecord {  // a delivered file already ingested, to skip it without hashing
  std::string path;
  std::int64_t size = 0;
  std::int64_t mtime_ns = 0;
  std::string sha256;
};

struct PendingIngest {
  std::int64_t id = 0;
  std::string session;
  std::string request;  // JSON: what was asked (sources, line, take)
  std::string started_at;
  std::int64_t pid = 0;
};

class FileTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  void add_object(const ObjectRecord& object);  // no change when it is already there
  std::optional<ObjectRecord> find_object(const std::string& sha256);
  std::vector<ObjectRecord> objects();  // by checksum

  void remember_source(const SourceRecord& source);
  std::optional<SourceRecord> find_source(const std::string& path);

  // An ingest is journalled while it runs, so that an interrupted one can be explained and
  // finished.
  std::int64_t begin_ingest(const PendingIngest& pending);
  void end_ingest(std::int64_t id);
  std::vector<PendingIngest> pending_ingests();
};

}  // namespace swh::store
