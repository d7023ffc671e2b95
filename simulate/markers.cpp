// Marker placement on the skeleton's segments, noise and occlusion.
#include "simulate/markers.hpp"

#include <algorithm>
#include <random>

#include "motion/forward_kinematics.hpp"
#include "motion/marker_set.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

constexpr double kPerformerHeight_mm = 1750;
constexpr double kNoise_mm = 0.4;
constexpr int kGaps = 3;

}  // namespace

SimulatedMarkers place_markers(const formats::BvhMotion& motion, std::int64_t first_frame,
                               std::uint64_t seed) {
  // Plug-in Gait's full body, each marker on the segment it is taped to, at its nominal place
  // in the CMU skeleton's units.
  const std::vector<motion::MarkerPlacement>& set = motion::plug_in_gait_full_body().markers;
  std::vector<int> joints;
  std::vector<Eigen::Vector3d> offsets;
  for (const motion::MarkerPlacement& p : set) {
    int j = motion.joint_index(p.segment);
    if (j < 0)
      throw Error(Errc::invalid_argument,
                  "the skeleton has no joint '" + p.segment + "' for marker " + p.label, {},
                  "use a CMU-style BVH");
    joints.push_back(j);
    offsets.push_back(*p.nominal_mm / motion::kCmuMillimetresPerUnit);
  }
  if (motion.frame_count == 0) throw Error(Errc::invalid_argument, "the motion has no frames");
  // Scale the skeleton to a performer of 1.75 m, from head to toe in the first frame.
  motion::BvhPose pose = motion::forward_kinematics(motion, 0);
  double top = -1e300, bottom = 1e300;
  for (const Eigen::Vector3d& p : pose.positions) {
    top = std::max(top, p.y());
    bottom = std::min(bottom, p.y());
  }
  SimulatedMarkers out;
  out.millimetres_per_unit = top > bottom ? kPerformerHeight_mm / (top - bottom) : 1.0;

  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0,
                                         kNoise_mm);  // libstdc++'s: the same everywhere swh builds
  formats::C3dFile& c3d = out.c3d;
  const std::size_t markers = set.size();
  c3d.point_rate = 1.0 / motion.frame_time_s;
  c3d.point_scale = -0.1;
  c3d.point_units = "mm";
  c3d.first_frame = first_frame;
  c3d.frame_count = static_cast<std::int64_t>(motion.frame_count);
  for (const motion::MarkerPlacement& p : set) c3d.point_labels.push_back(p.label);
  c3d.point_descriptions.assign(markers, "");
  c3d.positions.resize(motion.frame_count * markers * 3);
  c3d.residuals.assign(motion.frame_count * markers, 5);  // 0.5 mm
  c3d.camera_masks.assign(motion.frame_count * markers, 0x3f);
  for (std::size_t f = 0; f < motion.frame_count; ++f) {
    motion::forward_kinematics(motion, f, pose);
    for (std::size_t m = 0; m < markers; ++m) {
      std::size_t j = static_cast<std::size_t>(joints[m]);
      Eigen::Vector3d world = pose.positions[j] + pose.orientations[j] * offsets[m];
      // C3D's lab frame is z-up; the BVH is y-up.
      Eigen::Vector3d lab(world.x(), -world.z(), world.y());
      for (int axis = 0; axis < 3; ++axis) {
        c3d.positions[3 * (f * markers + m) + static_cast<std::size_t>(axis)] =
            static_cast<float>(lab[axis] * out.millimetres_per_unit + noise(rng));
      }
    }
  }
  // A few occlusions, on the hands and wrists where they happen most.
  const char* often_hidden[] = {"LWRA", "RWRB", "LFIN", "RFIN", "RWRA", "STRN"};
  for (int g = 0; g < kGaps && motion.frame_count > 40; ++g) {
    OcclusionGap gap;
    gap.marker = often_hidden[rng() % std::size(often_hidden)];
    gap.frame_count = 5 + static_cast<std::int64_t>(rng() % 26);
    gap.first_frame = static_cast<std::int64_t>(
        rng() % (motion.frame_count - static_cast<std::size_t>(gap.frame_count)));
    std::size_t m = static_cast<std::size_t>(c3d.point_index(gap.marker));
    for (std::int64_t f = gap.first_frame; f < gap.first_frame + gap.frame_count; ++f) {
      std::size_t i = static_cast<std::size_t>(f) * markers + m;
      c3d.residuals[i] = -1;
      c3d.camera_masks[i] = 0;
      for (int axis = 0; axis < 3; ++axis)
        c3d.positions[3 * i + static_cast<std::size_t>(axis)] = 0;
    }
    out.gaps.push_back(gap);
  }
  return out;
}

}  // namespace swh::simulate
