swh_add_library(swh_author SOURCES
  condition.cpp
  context.cpp
  generator.cpp
  grammar.cpp
  grammar_json.cpp
  network.cpp
  network_compiler.cpp
  network_dot.cpp
  path_count.cpp
  script.cpp
  PUBLIC_DEPS swh_core nlohmann_json::nlohmann_json
)
