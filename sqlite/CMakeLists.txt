# SQLite as swh uses it (WAL or rollback journal, foreign keys, blobs), for the session catalog
# and the unit database file a game reads.
swh_add_library(swh_sqlite SOURCES
  sqlite.cpp
  PUBLIC_DEPS swh_core
  PRIVATE_DEPS SQLite::SQLite3
)
