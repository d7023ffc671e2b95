swh_add_library(swh_ingest SOURCES
  byte_reader.cpp
  PUBLIC_DEPS swh_core
)
