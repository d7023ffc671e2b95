# Live capture: cameras recorded by swh itself (Aravis for GigE and USB3 Vision, V4L2), every
# frame placed on the session clock, written as the takes swh-ingestd ingests.
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
swh_add_library(swh_capture SOURCES
  aravis_source.cpp
  camera_clock.cpp
  frame_sidecar.cpp
  v4l2_source.cpp
  PUBLIC_DEPS swh_core
  PRIVATE_DEPS PkgConfig::ARAVIS
)
