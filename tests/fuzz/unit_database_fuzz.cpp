// Fuzzes the unit database reader (the file a game loads, which may reach it damaged): any
// bytes must open and read whole, or be refused with swh::Error — never crash or hand back
// samples or frames of another size than their unit says.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "swh/error.hpp"
#include "unitdb/unit_database.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string file =
      (std::filesystem::temp_directory_path() / ("swh_unit_fuzz_" + std::to_string(::getpid())))
          .string();
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    swh::unitdb::UnitDatabase units = swh::unitdb::UnitDatabase::open(file);
    units.network();
    units.report();
    for (const swh::unitdb::SoundUnit& s : units.sound_units()) {
      try {
        if (units.sound_samples(s.id).size() != static_cast<std::size_t>(s.sample_count))
          std::abort();
        const std::vector<std::int32_t> epochs = units.sound_epochs(s.id);
        for (std::size_t i = 0; i < epochs.size(); ++i)
          if (epochs[i] < 0 || epochs[i] >= s.sample_count || (i > 0 && epochs[i] <= epochs[i - 1]))
            std::abort();
      } catch (const swh::Error&) {
      }
    }
    for (const swh::unitdb::MotionUnit& m : units.motion_units()) {
      try {
        const swh::unitdb::UnitSkeleton skeleton = units.skeleton(m.skeleton_id);
        if (units.motion_frames(m.id).size() !=
            static_cast<std::size_t>(m.frame_count) * skeleton.channel_count)
          std::abort();
      } catch (const swh::Error&) {
      }
    }
  } catch (const swh::Error&) {
  }
  std::filesystem::remove(file);
  return 0;
}
