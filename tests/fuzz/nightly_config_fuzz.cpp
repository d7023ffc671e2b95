// Fuzzes the nightly job's configuration (nightly/nightly_config.hpp): any text must read or be
// refused with swh::Error; what reads names a database and a reports folder, keeps a night or
// more, and has no negative threshold.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "nightly/nightly_config.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  swh::nightly::NightlyConfig c;
  try {
    c = swh::nightly::parse_nightly_config(text, "/etc/swh/nightly.json");
  } catch (const swh::Error&) {
    return 0;
  }
  const swh::nightly::NightlyThresholds& t = c.thresholds;
  if (c.database.empty() || c.reports.empty() || c.keep_nights == 0) std::abort();
  if (c.database.front() != '/' || c.reports.front() != '/') std::abort();  // resolved
  if (!(t.joint_error_increase_mm >= 0) || !(t.spectral_distance_increase_db >= 0) ||
      !(t.stroke_offset_increase_ms >= 0) || !(t.cost_median_increase >= 0) ||
      !(t.cost_worst_increase >= 0))
    std::abort();
  return 0;
}
