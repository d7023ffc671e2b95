// Fuzzes the EAF reader (the documents analysts edit in ELAN and hand back): any bytes must read
// or be refused with swh::Error; what reads must write and read back to the same tiers.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "formats/eaf.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  swh::formats::EafDocument doc;
  try {
    doc = swh::formats::parse_eaf(bytes, "fuzz.eaf");
  } catch (const swh::Error&) {
    return 0;
  }
  // Written back, only time-aligned annotations keep their times; all must read again.
  for (swh::formats::EafTier& t : doc.tiers)
    std::erase_if(t.annotations, [](const auto& a) { return !a.start_ms || !a.end_ms; });
  swh::formats::EafDocument again;
  try {
    again = swh::formats::parse_eaf(swh::formats::eaf_text(doc), "again.eaf");
  } catch (const swh::Error&) {
    std::abort();  // what swh writes, swh must read
  }
  if (again.tiers.size() != doc.tiers.size()) std::abort();
  for (std::size_t t = 0; t < doc.tiers.size(); ++t)
    if (again.tiers[t].annotations.size() != doc.tiers[t].annotations.size()) std::abort();
  return 0;
}
