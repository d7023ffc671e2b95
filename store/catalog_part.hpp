// What every part of the session catalog (store/catalog.hpp) shares: the database it queries,
// and the way it stamps times.
#pragma once

#include <string>

#include "sqlite/sqlite.hpp"

namespace swh::store {

// A part of the catalog: a view of some of its tables, made on demand by Catalog (cheap to make
// and to copy; it must not outlive the catalog).
class CatalogPart {
 public:
  explicit CatalogPart(sqlite::Database& db) : db_(&db) {}

 protected:
  sqlite::Database& db() const { return *db_; }

 private:
  sqlite::Database* db_;
};

// The current time as ISO 8601 UTC with milliseconds, as the catalog records times.
std::string utc_now();

}  // namespace swh::store
