// A simulated capture hour of the tutor script, made once and kept under the build folder
// (SWH_BENCH_HOURS=0.1 for a shorter one), for the benchmarks that need a day's worth of takes.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "simulate/session.hpp"

namespace swh::bench {

inline double bench_hours() {
  const char* hours = std::getenv("SWH_BENCH_HOURS");
  return hours ? std::atof(hours) : 1.0;
}

// The folder `swh simulate --hours` wrote.
inline std::string capture_hour(double hours) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(SWH_BENCH_DATA) / ("capture-" + std::to_string(hours) + "h");
  if (fs::exists(folder / "session.json")) return folder.string();
  fs::remove_all(folder);
  simulate::SimulateOptions options;
  options.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  options.out = folder.string();
  options.hours = hours;
  simulate::simulate_session(options);
  return folder.string();
}

}  // namespace swh::bench
