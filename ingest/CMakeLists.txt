pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(LTC REQUIRED IMPORTED_TARGET ltc)

swh_add_library(swh_ingest SOURCES
  audio.cpp
  bvh.cpp
  byte_reader.cpp
  c3d_reader.cpp
  c3d_writer.cpp
  ltc.cpp
  probe.cpp
  PUBLIC_DEPS swh_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::SNDFILE PkgConfig::LTC
)
