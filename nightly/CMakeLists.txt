# The nightly job (`swh nightly`): rebuild, check by resynthesis, synthesize, compare with the
# last accepted night, accept or reject the unit database, report.
swh_add_library(swh_nightly SOURCES
  night.cpp
  night_report.cpp
  nightly_config.cpp
  PUBLIC_DEPS swh_core swh_store nlohmann_json::nlohmann_json
  PRIVATE_DEPS swh_units swh_unitdb swh_synth swh_author
)
