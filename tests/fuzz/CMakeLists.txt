# Fuzz targets for every parser of outside data. With SWH_FUZZ (clang) each links libFuzzer;
# otherwise each links replay_main.cpp and ctest replays its seed corpus, fixtures/fuzz/NAME/,
# so every build checks that the corpus (and any crash once found and added to it) still passes.
function(swh_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(SWH_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    set(replay_only -runs=0)
  else()
    add_executable(${name} ${ARG_SOURCES} replay_main.cpp)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  add_test(NAME ${name}.corpus
           COMMAND ${name} ${replay_only} ${SWH_SOURCE_ROOT}/fixtures/fuzz/${name})
endfunction()

swh_add_fuzz_target(timecode_fuzz SOURCES timecode_fuzz.cpp LIBS swh_core)
swh_add_fuzz_target(grammar_fuzz SOURCES grammar_fuzz.cpp LIBS swh_author)
swh_add_fuzz_target(c3d_fuzz SOURCES c3d_fuzz.cpp LIBS swh_formats)
swh_add_fuzz_target(bvh_fuzz SOURCES bvh_fuzz.cpp LIBS swh_formats swh_motion)
swh_add_fuzz_target(audio_fuzz SOURCES audio_fuzz.cpp LIBS swh_formats)
swh_add_fuzz_target(store_names_fuzz SOURCES store_names_fuzz.cpp LIBS swh_store)
swh_add_fuzz_target(textgrid_fuzz SOURCES textgrid_fuzz.cpp LIBS swh_formats)
swh_add_fuzz_target(eaf_fuzz SOURCES eaf_fuzz.cpp LIBS swh_formats)
swh_add_fuzz_target(unit_database_fuzz SOURCES unit_database_fuzz.cpp LIBS swh_unitdb)
swh_add_fuzz_target(marker_set_fuzz SOURCES marker_set_fuzz.cpp LIBS swh_marker_solve)
swh_add_fuzz_target(nightly_config_fuzz SOURCES nightly_config_fuzz.cpp LIBS swh_nightly)
