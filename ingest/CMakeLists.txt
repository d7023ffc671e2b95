# The ingest pipeline: takes read, synced and stored; the drop folder swh-ingestd watches.
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
swh_add_library(swh_ingest SOURCES
  audio_lag.cpp
  camera_timing.cpp
  captured_take.cpp
  drop_folder.cpp
  ingest_json.cpp
  sync.cpp
  take_ingest.cpp
  PUBLIC_DEPS swh_core nlohmann_json::nlohmann_json swh_formats swh_formats_media swh_store
    swh_capture
  PRIVATE_DEPS swh_author PkgConfig::FFTW
)
