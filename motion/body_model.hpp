// The skeleton the marker solver poses: a BVH hierarchy's joints (end sites included, so that
// indexes match the BVH's), each bone its template's offset fitted to the performer in
// millimetres, each joint's local rotation a quaternion, the root's translation. World
// transforms follow formats/bvh.hpp: world = parent's world · (offset, local rotation).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "formats/bvh.hpp"

namespace swh::motion {

struct BodyModel {
  std::vector<std::string> names;
  std::vector<int> parents;  // -1 for the root
  std::vector<bool> end_sites;
  // Each joint's offset from its parent in the template, in the template's units, and on the
  // performer in millimetres (the calibration's: a bone's length and, a little, its direction).
  std::vector<Eigen::Vector3d> template_offsets;
  std::vector<Eigen::Vector3d> offsets_mm;

  std::size_t size() const { return names.size(); }
  const Eigen::Vector3d& offset_mm(std::size_t joint) const { return offsets_mm[joint]; }
  int index(const std::string& name) const;  // -1 if absent
};

// The template's hierarchy, every bone scaled by `mm_per_unit` (the root's offset is the
// translation's).
BodyModel body_model_of(const formats::BvhMotion& skeleton, double mm_per_unit);

struct BodyPose {
  Eigen::Vector3d root_mm = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations;  // local, per joint

  static BodyPose rest(const BodyModel& body);  // every rotation the identity
};

struct WorldPose {
  std::vector<Eigen::Vector3d> positions;  // mm
  std::vector<Eigen::Matrix3d> rotations;
};

// Fills `world` (resized as needed).
void world_pose(const BodyModel& body, const BodyPose& pose, WorldPose& world);

// The joint's angles for its BVH rotation channels (degrees, in the order listed), of the
// two decompositions and their turns the one nearest `near` (the previous frame's), so that a
// joint's channels never jump by a turn or through a flip.
Eigen::Vector3d rotation_channels_near(const Eigen::Quaterniond& rotation,
                                       const std::vector<formats::BvhChannel>& channels,
                                       const Eigen::Vector3d& near_deg);

}  // namespace swh::motion
