swh_add_library(swh_align SOURCES
  script_words.cpp
  PUBLIC_DEPS swh_core
)
