# The unit database file: its schema, writer and the read API the game's synthesis uses.
swh_add_library(swh_unitdb SOURCES
  unit_database.cpp
  unit_report_json.cpp
  PUBLIC_DEPS swh_core swh_sqlite nlohmann_json::nlohmann_json
)
