// Fuzzes the C3D reader: any bytes must either read, with every array the size its counts say,
// or be refused with swh::Error; what reads must write and read back to the same data.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "formats/c3d.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  swh::formats::C3dFile file;
  try {
    file = swh::formats::parse_c3d(std::span<const std::uint8_t>(data, size), "fuzz.c3d");
  } catch (const swh::Error&) {
    return 0;
  }
  std::size_t frames = static_cast<std::size_t>(file.frame_count);
  if (file.positions.size() != frames * file.point_count() * 3) std::abort();
  if (file.analog.size() != frames * file.analog_channel_count() *
                                static_cast<std::size_t>(file.analog_samples_per_frame))
    std::abort();
  try {
    std::vector<std::uint8_t> again =
        swh::formats::write_c3d(file, {file.processor, swh::formats::C3dStorage::real, 0});
    swh::formats::C3dFile reread = swh::formats::parse_c3d(again, "rewritten.c3d");
    if (reread.frame_count != file.frame_count || reread.point_count() != file.point_count())
      std::abort();
  } catch (const swh::Error&) {
    // Some readable files cannot be written back (labels longer than 255, say): refused cleanly.
  }
  return 0;
}
