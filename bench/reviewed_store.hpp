// A simulated session in a store, ingested, aligned, proposed and confirmed by the automatic
// analyst, made once and kept under the build folder for the benchmarks that need reviewed
// takes (the unit database's build, unit selection). Making one takes minutes for a capture
// hour: alignment dominates.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "ingest/take_ingest.hpp"
#include "review/session_proposals.hpp"
#include "simulate/demo_analyst.hpp"
#include "simulate/session.hpp"
#include "store/session.hpp"

namespace swh::bench {

// `name` keys the store under the build folder; `simulated` is the folder `swh simulate` wrote
// (its grammar is the tutor's unless given). The session is called "bench".
inline std::string reviewed_store(const std::string& name, const std::string& simulated,
                                  int renditions = 1,
                                  const std::string& grammar = SWH_PROJECT_FIXTURES
                                  "/grammars/tutor.grammar") {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(SWH_BENCH_DATA) / ("reviewed-" + name);
  if (fs::exists(root / "reviewed")) return root.string();
  fs::remove_all(root);
  store::Store store = store::Store::open(root.string(), store::Store::Mode::create);
  store::SessionSpec spec;
  spec.name = "bench";
  spec.grammar = grammar;
  spec.renditions = renditions;
  spec.mocap_origin = "00:00:00:00";
  store::create_session(store, spec);
  ingest::ingest_take_folders(store, "bench", simulated);
  align::Aligner aligner;
  align::align_session(store, aligner, "bench", {});
  review::propose_session(store, "bench", {});
  simulate::confirm_automatically(store, "bench", simulated);
  std::ofstream(root / "reviewed") << "ingested, aligned, proposed and confirmed\n";
  return root.string();
}

}  // namespace swh::bench
