// One simulated capture session per test program and rate, made on first use and removed when
// the program ends: the tests that ingest and sync takes read it, never change it.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "simulate/session.hpp"
#include "store/session.hpp"
#include "store/store.hpp"

namespace swh::testing {

inline bool skeleton_available() {
  return std::filesystem::exists(simulate::SimulateOptions{}.skeleton);
}

// The session folder of the tutor grammar's script performed `renditions` times at `rate`.
inline const std::string& simulated_session(const std::string& rate = "25", int renditions = 1) {
  struct Sessions {
    std::filesystem::path root =
        std::filesystem::temp_directory_path() / ("swh_simulated_" + std::to_string(::getpid()));
    std::map<std::string, std::string> made;
    ~Sessions() { std::filesystem::remove_all(root); }
  };
  static Sessions sessions;
  const std::string key = rate + "x" + std::to_string(renditions);
  auto found = sessions.made.find(key);
  if (found != sessions.made.end()) return found->second;
  simulate::SimulateOptions o;
  o.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  o.out = (sessions.root / key).string();
  o.rate = FrameRate::parse(rate);
  o.renditions = renditions;
  simulate::simulate_session(o);
  return sessions.made.emplace(key, o.out).first->second;
}

// A new store at `folder` with session "day1" of the tutor grammar, whose script is
// `renditions` renditions of each line, as the simulated sessions above perform it.
inline store::Store tutor_store(const std::string& folder, int renditions = 1) {
  store::Store store = store::Store::open(folder, store::Store::Mode::create);
  store::SessionSpec spec;
  spec.name = "day1";
  spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  spec.renditions = renditions;
  spec.mocap_origin = "00:00:00:00";
  store::create_session(store, spec);
  return store;
}

}  // namespace swh::testing
