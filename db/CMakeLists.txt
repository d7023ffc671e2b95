swh_add_library(swh_db SOURCES
  catalog.cpp
  catalog_alignment.cpp
  catalog_annotations.cpp
  catalog_proposals.cpp
  sqlite.cpp
  unit_database.cpp
  PUBLIC_DEPS swh_core
  PRIVATE_DEPS SQLite::SQLite3
)
