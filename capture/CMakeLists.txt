# Live capture: cameras recorded by swh itself, every frame placed on the session clock, written
# as the takes swh-ingestd ingests. swh_capture is the clock and the per-frame sidecar, which
# ingest reads too; swh_capture_devices the cameras (Aravis for GigE and USB3 Vision, V4L2) and
# their recorder.
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
swh_add_library(swh_capture SOURCES
  camera_clock.cpp
  frame_sidecar.cpp
  PUBLIC_DEPS swh_core
)
swh_add_library(swh_capture_devices SOURCES
  aravis_source.cpp
  camera_recorder.cpp
  session_capture.cpp
  v4l2_source.cpp
  PUBLIC_DEPS swh_capture swh_store
  PRIVATE_DEPS swh_formats_video PkgConfig::ARAVIS
)
