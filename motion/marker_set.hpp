// Marker sets: which optical marker is taped to which segment of the skeleton it drives, how
// much the solver trusts it, and where on the segment it nominally sits. Vicon's Plug-in Gait
// full body (the capture simulator's 35 markers) is built in; any other set is a small text
// file (docs/solve.md):
//
//   # marker  segment  [weight]  [x y z: nominal position in the segment's frame, mm]
//   LFHD  Head         1   15 25 25
//   C7    Neck
//   stiffen LeftShoulder 10000     # mm² per rad² of rotation from the zero pose
//
// A segment is a joint of the skeleton (the CMU hierarchy the synthesis uses: Head, LeftArm,
// RightForeArm, ...): the marker moves with that joint's rotation.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/point_tracks.hpp"
#include "formats/bvh.hpp"

namespace swh::motion {

struct MarkerPlacement {
  std::string label;
  std::string segment;
  double weight = 1;
  // In the segment's frame, millimetres; none: the middle of the segment's bone, left for the
  // calibration to find.
  std::optional<Eigen::Vector3d> nominal_mm;
};

// A joint the markers cannot turn on their own, held near the zero pose: a clavicle, the
// halves of a pelvis.
struct StiffJoint {
  std::string joint;
  double stiffness = 0;  // mm² per rad² of rotation from the zero pose
};

struct MarkerSet {
  std::string name;  // "Plug-in Gait full body", or the file's path
  std::vector<MarkerPlacement> markers;
  std::vector<StiffJoint> stiff_joints;

  const MarkerPlacement* find(std::string_view label) const;
};

// Plug-in Gait's full-body markers on the CMU skeleton, as the capture simulator tapes them:
// their nominal places for the CMU skeleton stood 1.75 m tall, kCmuMillimetresPerUnit a unit.
const MarkerSet& plug_in_gait_full_body();
inline constexpr double kCmuMillimetresPerUnit = 65.887;

// Throws swh::Error (parse_error with the line) for a line that is not a placement, a weight
// that is not positive or a label given twice.
MarkerSet parse_marker_set(std::string_view text, std::string source);
MarkerSet read_marker_set(const std::string& path);

// Which tracked point each marker of the set is: a label matches with or without a subject
// prefix ("Nick01:LFHD" is LFHD), case aside; given a subject, only that subject's points.
struct MarkerBinding {
  std::vector<int> point_of_marker;  // per marker of the set: index in the tracks, or -1
  std::vector<std::string> missing;  // the set's markers the tracks lack
  std::vector<std::string> unused;   // tracked points the set does not name
  // The subjects whose points match a marker, when more than one does ("Human1", "Human2").
  std::vector<std::string> subjects;
};
MarkerBinding bind_markers(const MarkerSet& set, const PointTracks& tracks,
                           const std::string& subject = {});

// Checks that every segment is a joint of the skeleton; throws swh::Error (invalid_argument)
// naming the first that is not.
void check_segments(const MarkerSet& set, const formats::BvhMotion& skeleton);

}  // namespace swh::motion
