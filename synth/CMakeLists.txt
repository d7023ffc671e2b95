# The library a game links: it must not pull in capture dependencies (OpenCV, Aravis, V4L2,
# pocketsphinx). tests/link checks that.
swh_add_library(swh_synth SOURCES
  batch.cpp
  character.cpp
  costs.cpp
  motion_track.cpp
  plan.cpp
  plan_json.cpp
  psola.cpp
  selection.cpp
  speech_track.cpp
  time_warp.cpp
  timeline.cpp
  unit_library.cpp
  utterance.cpp
  PUBLIC_DEPS swh_core swh_unitdb swh_author swh_formats swh_motion Eigen3::Eigen nlohmann_json::nlohmann_json
)

# The game's SDK: libswh_synth.so (with an soname), exporting only the public API of
# include/swh/ (synth/sdk.map), its headers, a CMake package (find_package(swh) gives
# swh::synth), a pkg-config file (swh.pc). Everything it needs of swh's static libraries is
# inside it; what it loads besides is SQLite, libsndfile and the C++ runtime.
add_library(swh_synth_sdk SHARED sdk.cpp)
target_link_libraries(swh_synth_sdk PRIVATE $<LINK_LIBRARY:WHOLE_ARCHIVE,swh_synth>)
target_link_options(swh_synth_sdk PRIVATE LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/sdk.map
                    LINKER:--no-undefined)
set_target_properties(swh_synth_sdk PROPERTIES
  OUTPUT_NAME swh_synth EXPORT_NAME synth
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sdk.map)
target_include_directories(swh_synth_sdk INTERFACE
  $<BUILD_INTERFACE:${SWH_SOURCE_ROOT}/include> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(swh_synth_sdk INTERFACE cxx_std_17)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS swh_synth_sdk EXPORT swhTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${SWH_SOURCE_ROOT}/include/swh/character.hpp ${SWH_SOURCE_ROOT}/include/swh/error.hpp
              ${SWH_SOURCE_ROOT}/include/swh/enum_names.hpp
              ${SWH_SOURCE_ROOT}/include/swh/gesture_class.hpp
              ${CMAKE_BINARY_DIR}/include/swh/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/swh COMPONENT sdk)
install(EXPORT swhTargets NAMESPACE swh:: FILE swhTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swh COMPONENT sdk)
configure_package_config_file(swhConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/swhConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/swhConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swhConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/swhConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swh COMPONENT sdk)
file(RELATIVE_PATH SWH_PREFIX_FROM_PKGCONFIG ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig
     ${CMAKE_INSTALL_PREFIX})
configure_file(swh.pc.in ${CMAKE_CURRENT_BINARY_DIR}/swh.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT sdk)
