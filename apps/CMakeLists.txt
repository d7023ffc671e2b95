add_executable(swh
  swh/main.cpp
  swh/align_command.cpp
  swh/db_command.cpp
  swh/grammar_command.cpp
  swh/preview_command.cpp
  swh/probe_command.cpp
  swh/prosody_command.cpp
  swh/review_command.cpp
  swh/serve_command.cpp
  swh/session_command.cpp
  swh/simulate_command.cpp
  swh/synth_command.cpp
  swh/timecode_command.cpp
)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(swh PRIVATE swh_core swh_author swh_formats swh_formats_media swh_store swh_unitdb swh_motion swh_align swh_ingest swh_prosody swh_review swh_simulate swh_simulate_score swh_synth swh_units swh_preview CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)

# The ingest daemon; its systemd unit is installed beside it.
find_package(spdlog REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_executable(swh-ingestd swh-ingestd/main.cpp)
target_link_libraries(swh-ingestd PRIVATE swh_ingest swh_store swh_align CLI11::CLI11 spdlog::spdlog PkgConfig::SYSTEMD)
install(TARGETS swh swh-ingestd RUNTIME DESTINATION bin)
install(FILES swh-ingestd/swh-ingestd@.service DESTINATION lib/systemd/system)
