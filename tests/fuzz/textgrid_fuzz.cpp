// Fuzzes the TextGrid reader (the files analysts edit in Praat and hand back): any bytes must
// read or be refused with swh::Error; what reads must write and read back to the same tiers.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "formats/textgrid.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  swh::formats::TextGrid grid;
  try {
    grid = swh::formats::parse_textgrid(bytes, "fuzz.TextGrid");
  } catch (const swh::Error&) {
    return 0;
  }
  swh::formats::TextGrid again;
  try {
    again = swh::formats::parse_textgrid(swh::formats::textgrid_text(grid), "again.TextGrid");
  } catch (const swh::Error&) {
    std::abort();  // what swh writes, swh must read
  }
  if (again.tiers.size() != grid.tiers.size()) std::abort();
  for (std::size_t t = 0; t < grid.tiers.size(); ++t) {
    if (again.tiers[t].name != grid.tiers[t].name ||
        again.tiers[t].points.size() != grid.tiers[t].points.size())
      std::abort();
  }
  return 0;
}
