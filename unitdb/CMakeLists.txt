# The unit database file: its schema, writer and the read API the game's synthesis uses.
swh_add_library(swh_unitdb SOURCES
  unit_database.cpp
  PUBLIC_DEPS swh_core swh_sqlite
)
