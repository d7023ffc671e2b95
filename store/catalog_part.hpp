// What every part of the session catalog (store/catalog.hpp) shares: the database it queries,
// and the way it stamps times.
#pragma once

#include <cstddef>
#include <string>

#include "sqlite/sqlite.hpp"
#include "swh/enum_names.hpp"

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

// A kind stored by its name. A name this swh does not know means a newer swh or a hand wrote it:
// swh::Error, not a guess.
template <typename Enum, std::size_t N>
Enum column_kind(const sqlite::Statement& row, int column, const EnumNames<Enum, N>& names) {
  ErrorPosition where;
  where.source = "the session catalog";
  return names.parse(row.column_text(column), where);
}

// The current time as ISO 8601 UTC with milliseconds, as the catalog records times.
std::string utc_now();

}  // namespace swh::store
