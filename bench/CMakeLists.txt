add_executable(swh_bench timecode_bench.cpp)
target_link_libraries(swh_bench PRIVATE swh_core benchmark::benchmark benchmark::benchmark_main)
