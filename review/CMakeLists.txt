# What analysts review: the measurements of a stored take and the proposals made from them.
swh_add_library(swh_review SOURCES
  session_proposals.cpp
  take_analysis.cpp
  truth_score.cpp
  PUBLIC_DEPS swh_core swh_db swh_ingest swh_prosody
  PRIVATE_DEPS swh_align nlohmann_json::nlohmann_json
)
