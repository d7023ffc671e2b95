# The studio in the browser (`swh studio`): one HTTP server for a session's operator and
# analysts — its pages, its state as JSON, its media, the analysts' decisions.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
swh_add_library(swh_studio SOURCES
  decisions.cpp
  studio_server.cpp
  take_view.cpp
  PUBLIC_DEPS swh_core swh_store swh_review nlohmann_json::nlohmann_json
  PRIVATE_DEPS swh_capture_devices swh_formats_video PkgConfig::HTTPLIB
)
