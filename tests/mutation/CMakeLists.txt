# The mutation campaign (campaign.cpp): CI runs a fixed-seed sample and every input that ever
# failed (fixtures/mutants); `make fuzz-campaign HOURS=N` runs it for longer.
add_executable(swh-mutation-campaign campaign.cpp)
target_link_libraries(swh-mutation-campaign PRIVATE swh_commands)
target_include_directories(swh-mutation-campaign PRIVATE ${SWH_SOURCE_ROOT} ${SWH_SOURCE_ROOT}/tests)
target_compile_definitions(swh-mutation-campaign PRIVATE
  SWH_BINARY="$<TARGET_FILE:swh>"
  SWH_SHARED_FIXTURES="${SWH_SHARED_FIXTURES}"
  SWH_PROJECT_FIXTURES="${SWH_SOURCE_ROOT}/fixtures")
add_dependencies(swh-mutation-campaign swh swh-commands)

# Under the sanitizers every command is several times slower: a smaller sample.
if(SWH_SANITIZE)
  set(SWH_MUTANTS 200)
else()
  set(SWH_MUTANTS 1500)
endif()
add_test(NAME mutation.campaign
  COMMAND swh-mutation-campaign --work ${CMAKE_BINARY_DIR}/mutation --mutants ${SWH_MUTANTS} --seed 1 --jobs 2)
add_test(NAME mutation.fixtures
  COMMAND swh-mutation-campaign --work ${CMAKE_BINARY_DIR}/mutation --replay ${SWH_SOURCE_ROOT}/fixtures/mutants --jobs 1)
set_tests_properties(mutation.campaign mutation.fixtures PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
