add_executable(swh
  swh/main.cpp
  swh/grammar_command.cpp
  swh/probe_command.cpp
  swh/session_command.cpp
  swh/simulate_command.cpp
  swh/timecode_command.cpp
)
target_compile_definitions(swh PRIVATE SWH_VERSION="${PROJECT_VERSION}")
target_link_libraries(swh PRIVATE swh_core swh_author swh_ingest swh_simulate CLI11::CLI11 nlohmann_json::nlohmann_json)
