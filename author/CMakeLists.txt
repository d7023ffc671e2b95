swh_add_library(swh_author SOURCES
  context.cpp
  PUBLIC_DEPS swh_core nlohmann_json::nlohmann_json
)
