# swh is two programs. `swh` answers the quick commands itself (--version, timecode, probe of
# C3D, BVH and audio) on core and the small codecs, so that a script calling it thousands of
# times does not load OpenCV, libav, SQLite and pocketsphinx each time; it runs swh-commands,
# which has every command, for the rest (apps/swh/main.cpp).
add_library(swh_cli_common OBJECT swh/run.cpp swh/timecode_command.cpp swh/probe_command.cpp)
target_link_libraries(swh_cli_common PUBLIC swh_core swh_formats CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(swh swh/main.cpp)
target_link_libraries(swh PRIVATE swh_cli_common)

# Every command, as a library: swh-commands is its main, and the mutation campaign
# (tests/mutation/) runs the commands in its own processes.
add_library(swh_commands STATIC
  swh/every_command.cpp
  swh/align_command.cpp
  swh/capture_command.cpp
  swh/db_command.cpp
  swh/grammar_command.cpp
  swh/nightly_command.cpp
  swh/preview_command.cpp
  swh/prosody_command.cpp
  swh/review_command.cpp
  swh/serve_command.cpp
  swh/studio_command.cpp
  swh/until_stopped.cpp
  swh/session_command.cpp
  swh/simulate_command.cpp
  swh/solve_command.cpp
  swh/synth_command.cpp
)
target_link_libraries(swh_commands PUBLIC swh_cli_common swh_author swh_formats_media swh_store swh_unitdb swh_motion swh_marker_solve swh_session_solve swh_align swh_ingest swh_prosody swh_review swh_simulate swh_simulate_score swh_synth swh_units swh_preview swh_capture_devices swh_studio swh_nightly PkgConfig::HTTPLIB)
target_compile_definitions(swh_commands PRIVATE SWH_STUDIO_PAGES="${CMAKE_BINARY_DIR}/web/studio")
add_executable(swh-commands swh/commands_main.cpp)
target_link_libraries(swh-commands PRIVATE swh_commands)

# The ingest daemon; its systemd unit is installed beside it.
find_package(spdlog REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# What both daemons share: options, the store, the session's lock, the log, exit codes.
add_library(swh_daemon STATIC daemon/daemon.cpp)
target_link_libraries(swh_daemon PUBLIC swh_store CLI11::CLI11 spdlog::spdlog)
target_include_directories(swh_daemon PUBLIC ${SWH_SOURCE_ROOT})
add_executable(swh-ingestd swh-ingestd/main.cpp)
target_link_libraries(swh-ingestd PRIVATE swh_daemon swh_ingest swh_align PkgConfig::SYSTEMD)
# The capture daemon: the session's cameras recorded into takes (capture/session_capture.hpp).
add_executable(swh-captured swh-captured/main.cpp)
target_link_libraries(swh-captured PRIVATE swh_daemon swh_capture_devices PkgConfig::SYSTEMD)
install(TARGETS swh swh-ingestd swh-captured RUNTIME DESTINATION bin)
install(TARGETS swh-commands RUNTIME DESTINATION libexec/swh)
# Each daemon's systemd unit names the installed paths (its @PLACEHOLDER@ the installed
# program); a copy naming the build's daemon is what tests/systemd/ verifies, in
# build/systemd/.
include(GNUInstallDirs)
set(SWH_SYSCONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR})
set(SWH_DOCDIR ${CMAKE_INSTALL_FULL_DOCDIR})
function(swh_systemd_unit source unit placeholder program)
  set(${placeholder} ${CMAKE_INSTALL_FULL_BINDIR}/${program})
  configure_file(${source} ${unit} @ONLY)
  set(${placeholder} $<TARGET_FILE:${program}>)
  configure_file(${source} build-${unit}.in @ONLY)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/systemd/${unit}
       INPUT ${CMAKE_CURRENT_BINARY_DIR}/build-${unit}.in)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${unit} DESTINATION lib/systemd/system)
endfunction()
swh_systemd_unit(swh-ingestd/swh-ingestd@.service.in swh-ingestd@.service SWH_INGESTD swh-ingestd)
swh_systemd_unit(swh-captured/swh-captured@.service.in swh-captured@.service SWH_CAPTURED
                 swh-captured)
swh_systemd_unit(swh/swh-nightly.service.in swh-nightly.service SWH swh)
configure_file(swh/swh-nightly.timer ${CMAKE_BINARY_DIR}/systemd/swh-nightly.timer COPYONLY)
install(FILES swh/swh-nightly.timer DESTINATION lib/systemd/system)
