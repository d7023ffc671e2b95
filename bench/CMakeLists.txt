add_executable(swh_bench timecode_bench.cpp grammar_bench.cpp ingest_bench.cpp simulate_bench.cpp store_bench.cpp align_bench.cpp pitch_bench.cpp propose_bench.cpp startup_bench.cpp synth_bench.cpp units_bench.cpp solve_bench.cpp)
target_link_libraries(swh_bench PRIVATE swh_core swh_author swh_formats swh_formats_video swh_formats_media swh_store swh_unitdb swh_motion swh_marker_solve swh_align swh_ingest swh_prosody swh_review swh_units swh_synth swh_simulate swh_simulate_score nlohmann_json::nlohmann_json benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(swh_bench PRIVATE SWH_PROJECT_FIXTURES="${SWH_SOURCE_ROOT}/fixtures"
  SWH_SOURCE_ROOT="${SWH_SOURCE_ROOT}" SWH_BENCH_DATA="${CMAKE_BINARY_DIR}/bench-data"
  SWH_SHARED_FIXTURES="${SWH_SOURCE_ROOT}/../shared/fixtures" SWH_PROGRAM="$<TARGET_FILE:swh>")
add_dependencies(swh_bench swh swh-commands)
# ingest_bench.cpp replaces operator new/delete with malloc/free to count the heap; GCC cannot
# see that the pair matches and warns at every inlined delete.
target_compile_options(swh_bench PRIVATE -Wno-mismatched-new-delete)

# Cameras: a program of its own, which runs itself in a private network namespace.
add_executable(swh_capture_bench capture_bench.cpp)
target_link_libraries(swh_capture_bench PRIVATE swh_capture_devices nlohmann_json::nlohmann_json
  benchmark::benchmark)
target_include_directories(swh_capture_bench PRIVATE ${SWH_SOURCE_ROOT}/tests)
target_compile_definitions(swh_capture_bench PRIVATE SWH_PROJECT_FIXTURES="${SWH_SOURCE_ROOT}/fixtures"
  SWH_BINARY="$<TARGET_FILE:swh>" SWH_CAPTURED="$<TARGET_FILE:swh-captured>")
add_dependencies(swh_capture_bench swh swh-captured)
