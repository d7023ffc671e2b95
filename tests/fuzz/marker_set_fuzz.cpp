// Fuzzes the marker-set reader (motion/marker_set.hpp): any text must read or be refused with
// swh::Error; what reads places every marker once, with a positive weight and finite numbers.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string_view>

#include "motion/marker_set.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  swh::motion::MarkerSet set;
  try {
    set = swh::motion::parse_marker_set(text, "fuzz.markers");
  } catch (const swh::Error&) {
    return 0;
  }
  if (set.markers.empty()) std::abort();
  std::set<std::string> labels;
  for (const swh::motion::MarkerPlacement& m : set.markers) {
    if (!labels.insert(m.label).second || m.segment.empty() || !(m.weight > 0)) std::abort();
    if (m.nominal_mm && !m.nominal_mm->allFinite()) std::abort();
  }
  for (const swh::motion::StiffJoint& s : set.stiff_joints)
    if (!(s.stiffness > 0)) std::abort();
  return 0;
}
