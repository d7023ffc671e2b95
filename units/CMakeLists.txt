# The nightly build of the unit database from the session store.
swh_add_library(swh_units SOURCES
  resynthesis.cpp
  resynthesis_json.cpp
  unit_build.cpp
  unit_cuts.cpp
  PUBLIC_DEPS swh_core swh_unitdb swh_store swh_review swh_synth
  PRIVATE_DEPS swh_author swh_prosody swh_formats swh_motion
)
