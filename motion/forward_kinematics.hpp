// Forward kinematics of a BVH skeleton: world joint positions and orientations of a frame, with
// the conventions formats/bvh.hpp states (local transform = OFFSET plus position channels, then
// the rotation channels in the order listed; world = parent's world times local).
//
//   formats::BvhMotion motion = formats::read_bvh("01_01.bvh");
//   BvhPose pose = forward_kinematics(motion, frame);   // pose.positions[joint], world units
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "core/point_tracks.hpp"
#include "formats/bvh.hpp"

namespace swh::motion {

struct BvhPose {
  std::vector<Eigen::Vector3d> positions;        // world, per joint (end sites included)
  std::vector<Eigen::Quaterniond> orientations;  // world
};

// Fills `pose` (resized as needed, so a caller can reuse it across frames).
void forward_kinematics(const formats::BvhMotion& motion, std::size_t frame, BvhPose& pose);
BvhPose forward_kinematics(const formats::BvhMotion& motion, std::size_t frame);

// The local rotation that a joint's rotation channels give for the angles in degrees.
Eigen::Quaterniond bvh_rotation(std::span<const formats::BvhChannel> channels,
                                std::span<const double> values);

// Every joint and end site, all seen; BVH does not record its length unit, hence
// `metres_per_unit` (centimetres by default, as the simulator and most exporters write).
PointTracks joint_tracks(const formats::BvhMotion& motion, double metres_per_unit = 0.01);

}  // namespace swh::motion
