pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

swh_add_library(swh_ingest SOURCES
  audio.cpp
  bvh.cpp
  byte_reader.cpp
  c3d_reader.cpp
  c3d_writer.cpp
  probe.cpp
  PUBLIC_DEPS swh_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::SNDFILE
)
