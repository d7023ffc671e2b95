// Fuzzes the BVH reader: any text must read or be refused with swh::Error; what reads must
// survive forward kinematics and write back to the same values.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "formats/bvh.hpp"
#include "motion/forward_kinematics.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  swh::formats::BvhMotion motion;
  try {
    motion = swh::formats::parse_bvh(text, "fuzz.bvh");
  } catch (const swh::Error&) {
    return 0;
  }
  if (motion.values.size() != motion.frame_count * motion.channel_count) std::abort();
  if (motion.frame_count > 0) swh::motion::forward_kinematics(motion, 0);
  swh::formats::BvhMotion again =
      swh::formats::parse_bvh(swh::formats::write_bvh(motion), "again.bvh");
  if (again.values.size() != motion.values.size() || again.joints.size() != motion.joints.size())
    std::abort();
  for (std::size_t i = 0; i < motion.values.size(); ++i) {
    if (again.values[i] != motion.values[i] && !(motion.values[i] != motion.values[i]))
      std::abort();
  }
  return 0;
}
