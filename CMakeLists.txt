# swh: builds animated conversational characters from recordings of human performance.
cmake_minimum_required(VERSION 3.25)
project(swh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SWH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWH_FUZZ "Build the fuzz targets with libFuzzer (needs clang)" OFF)
option(SWH_BENCH "Build the benchmarks" ON)

# A program records only the shared libraries it uses, whatever its static libraries could need
# (tests/link checks what each brings along).
add_link_options(LINKER:--as-needed)
add_compile_options(-Wall -Wextra -Werror -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SWH_FUZZ)
  # Coverage instrumentation for every library the fuzz targets reach.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SWH_SANITIZE)
  # -O1, as AddressSanitizer's documentation advises for a usable speed.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -O1)
  # At -O1 with the sanitizers GCC 12 warns of std::regex's own members as maybe uninitialized
  # (a known false positive); the RelWithDebInfo build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# Every library includes its headers as "core/timecode.hpp", from the repository root; the
# game's public headers are include/swh/ (installed as <swh/character.hpp>), and the version
# header is generated into the build's include/swh/.
set(SWH_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(include/swh/version.hpp.in ${CMAKE_BINARY_DIR}/include/swh/version.hpp @ONLY)
# The synthesis is also a shared library for games (synth/CMakeLists.txt): everything it
# gathers from the static libraries is position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# swh_add_library(name SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
function(swh_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${SWH_SOURCE_ROOT} ${SWH_SOURCE_ROOT}/include
                                            ${CMAKE_BINARY_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)

add_subdirectory(core)
add_subdirectory(author)
add_subdirectory(formats)
add_subdirectory(sqlite)
add_subdirectory(store)
add_subdirectory(unitdb)
add_subdirectory(motion)
add_subdirectory(ingest)
add_subdirectory(capture)
add_subdirectory(align)
add_subdirectory(prosody)
add_subdirectory(review)
add_subdirectory(units)
add_subdirectory(synth)
add_subdirectory(preview)
add_subdirectory(simulate)
add_subdirectory(studio)
add_subdirectory(nightly)
add_subdirectory(apps)
add_subdirectory(web)

enable_testing()
add_subdirectory(tests)
if(SWH_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
