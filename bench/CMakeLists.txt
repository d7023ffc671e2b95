add_executable(swh_bench timecode_bench.cpp grammar_bench.cpp)
target_link_libraries(swh_bench PRIVATE swh_core swh_author benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(swh_bench PRIVATE SWH_PROJECT_FIXTURES="${SWH_SOURCE_ROOT}/fixtures")
