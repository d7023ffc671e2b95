// A game links swh_synth (with the unit database's read API in swh_unitdb): this test binary links
// swh_synth alone and checks, from the shared objects the loader actually mapped, that no
// capture dependency came along.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "swh/error.hpp"
#include "synth/time_warp.hpp"
#include "unitdb/unit_database.hpp"

namespace {

TEST(SynthLinkClosure, LoadsNoCaptureDependency) {
  // Use the library and the unit database's read API so that the linker cannot drop them.
  EXPECT_DOUBLE_EQ(swh::synth::TimeWarp::through({0, 1}, {0, 2}).to_target(1), 2.0);
  EXPECT_THROW(swh::unitdb::UnitDatabase::open("/nonexistent/units.sqlite"), swh::Error);
  std::ifstream maps("/proc/self/maps");
  ASSERT_TRUE(maps) << "needs /proc (Linux)";
  std::string line;
  int libraries = 0;
  while (std::getline(maps, line)) {
    if (line.find(".so") == std::string::npos) continue;
    ++libraries;
    for (const char* forbidden : {"opencv", "aravis", "v4l", "pocketsphinx", "sphinxbase",
                                  "avformat", "avcodec", "espeak", "ltc"}) {
      EXPECT_EQ(line.find(std::string("lib") + forbidden), std::string::npos)
          << "swh_synth pulled in " << forbidden << ": " << line;
    }
  }
  EXPECT_GT(libraries, 0) << "no shared objects seen: the check would pass vacuously";
}

}  // namespace
