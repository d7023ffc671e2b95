// The catalog's objects, delivered files and ingest journal: schema and queries.
#include "store/catalog_files.hpp"

#include "store/catalog_migrations.hpp"

namespace swh::store {

namespace migrations {

const char kFiles1[] = R"sql(
CREATE TABLE objects (
  sha256 TEXT PRIMARY KEY,
  size INTEGER NOT NULL,
  path TEXT NOT NULL,
  added_at TEXT NOT NULL
);
CREATE TABLE pending_ingests (
  id INTEGER PRIMARY KEY,
  session TEXT NOT NULL,
  request TEXT NOT NULL,
  started_at TEXT NOT NULL,
  pid INTEGER NOT NULL
);
CREATE TABLE source_files (
  path TEXT PRIMARY KEY,
  size INTEGER NOT NULL,
  mtime_ns INTEGER NOT NULL,
  sha256 TEXT NOT NULL REFERENCES objects(sha256)
);
)sql";

}  // namespace migrations

void FileTable::add_object(const ObjectRecord& o) {
  sqlite::Statement insert =
      db().prepare("INSERT OR IGNORE INTO objects (sha256, size, path, added_at) VALUES (?,?,?,?)");
  insert.bind(1, o.sha256).bind(2, o.size).bind(3, o.path).bind(4, utc_now());
  insert.run();
}

std::optional<ObjectRecord> FileTable::find_object(const std::string& sha256) {
  sqlite::Statement query = db().prepare("SELECT sha256, size, path FROM objects WHERE sha256 = ?");
  query.bind(1, sha256);
  if (!query.step()) return std::nullopt;
  return ObjectRecord{query.column_text(0), query.column_int(1), query.column_text(2)};
}

std::vector<ObjectRecord> FileTable::objects() {
  sqlite::Statement query = db().prepare("SELECT sha256, size, path FROM objects ORDER BY sha256");
  std::vector<ObjectRecord> out;
  while (query.step())
    out.push_back({query.column_text(0), query.column_int(1), query.column_text(2)});
  return out;
}

void FileTable::remember_source(const SourceRecord& s) {
  sqlite::Statement insert = db().prepare(
      "INSERT OR REPLACE INTO source_files (path, size, mtime_ns, sha256) VALUES (?,?,?,?)");
  insert.bind(1, s.path).bind(2, s.size).bind(3, s.mtime_ns).bind(4, s.sha256);
  insert.run();
}

std::optional<SourceRecord> FileTable::find_source(const std::string& path) {
  sqlite::Statement query =
      db().prepare("SELECT path, size, mtime_ns, sha256 FROM source_files WHERE path = ?");
  query.bind(1, path);
  if (!query.step()) return std::nullopt;
  return SourceRecord{query.column_text(0), query.column_int(1), query.column_int(2),
                      query.column_text(3)};
}

std::int64_t FileTable::begin_ingest(const PendingIngest& p) {
  sqlite::Statement insert = db().prepare(
      "INSERT INTO pending_ingests (session, request, started_at, pid) VALUES (?,?,?,?)");
  insert.bind(1, p.session)
      .bind(2, p.request)
      .bind(3, p.started_at.empty() ? utc_now() : p.started_at)
      .bind(4, p.pid);
  insert.run();
  return db().last_insert_rowid();
}

void FileTable::end_ingest(std::int64_t id) {
  sqlite::Statement erase = db().prepare("DELETE FROM pending_ingests WHERE id = ?");
  erase.bind(1, id);
  erase.run();
}

std::vector<PendingIngest> FileTable::pending_ingests() {
  sqlite::Statement query =
      db().prepare("SELECT id, session, request, started_at, pid FROM pending_ingests ORDER BY id");
  std::vector<PendingIngest> out;
  while (query.step()) {
    out.push_back({query.column_int(0), query.column_text(1), query.column_text(2),
                   query.column_text(3), query.column_int(4)});
  }
  return out;
}

}  // namespace swh::store
