swh_add_library(swh_ingest SOURCES
  bvh.cpp
  byte_reader.cpp
  c3d_reader.cpp
  c3d_writer.cpp
  probe.cpp
  PUBLIC_DEPS swh_core Eigen3::Eigen
)
