#include "motion/body_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swh/error.hpp"

namespace swh::motion {

int BodyModel::index(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name && !end_sites[j]) return static_cast<int>(j);
  return -1;
}

BodyModel body_model_of(const formats::BvhMotion& skeleton, double mm_per_unit) {
  BodyModel body;
  for (const formats::BvhJoint& j : skeleton.joints) {
    body.names.push_back(j.name);
    body.parents.push_back(j.parent);
    body.end_sites.push_back(j.end_site);
    body.template_offsets.push_back(j.parent < 0 ? Eigen::Vector3d::Zero() : j.offset);
    body.offsets_mm.push_back(body.template_offsets.back() * mm_per_unit);
  }
  return body;
}

BodyPose BodyPose::rest(const BodyModel& body) {
  BodyPose pose;
  pose.rotations.assign(body.size(), Eigen::Quaterniond::Identity());
  return pose;
}

void world_pose(const BodyModel& body, const BodyPose& pose, WorldPose& world) {
  world.positions.resize(body.size());
  world.rotations.resize(body.size());
  for (std::size_t j = 0; j < body.size(); ++j) {
    const Eigen::Matrix3d local = pose.rotations[j].toRotationMatrix();
    const int p = body.parents[j];
    if (p < 0) {
      world.positions[j] = pose.root_mm;
      world.rotations[j] = local;
    } else {
      const std::size_t parent = static_cast<std::size_t>(p);
      world.positions[j] = world.positions[parent] + world.rotations[parent] * body.offset_mm(j);
      world.rotations[j] = world.rotations[parent] * local;
    }
  }
}

namespace {

int axis_of(formats::BvhChannel c) {
  switch (c) {
    case formats::BvhChannel::x_rotation:
      return 0;
    case formats::BvhChannel::y_rotation:
      return 1;
    case formats::BvhChannel::z_rotation:
      return 2;
    default:
      return -1;
  }
}

double nearest_turn(double angle, double near) {
  const double turn = 2 * std::numbers::pi;
  return angle + turn * std::round((near - angle) / turn);
}

}  // namespace

Eigen::Vector3d rotation_channels_near(const Eigen::Quaterniond& rotation,
                                       const std::vector<formats::BvhChannel>& channels,
                                       const Eigen::Vector3d& near_deg) {
  std::vector<std::size_t> axes;
  for (formats::BvhChannel c : channels)
    if (const int a = axis_of(c); a >= 0) axes.push_back(static_cast<std::size_t>(a));
  if (axes.size() != 3 || axes[0] == axes[1] || axes[1] == axes[2] || axes[0] == axes[2])
    throw Error(Errc::unsupported,
                "a solved joint needs three rotation channels about distinct axes");
  const std::size_t i = axes[0], j = axes[1], k = axes[2];
  // R = R_i(a) R_j(b) R_k(c); the sign is that of the permutation (i j k).
  const double s = (j == (i + 1) % 3) ? 1.0 : -1.0;
  const Eigen::Matrix3d R = rotation.normalized().toRotationMatrix();
  const auto at = [&R](std::size_t r, std::size_t c) {
    return R(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  };
  const double b = std::asin(std::clamp(s * at(i, k), -1.0, 1.0));
  const double a = std::atan2(-s * at(j, k), at(k, k));
  const double c = std::atan2(-s * at(i, j), at(i, i));
  const Eigen::Vector3d near = near_deg * (std::numbers::pi / 180);
  const auto placed = [&near](Eigen::Vector3d v) {
    for (int axis = 0; axis < 3; ++axis) v[axis] = nearest_turn(v[axis], near[axis]);
    return v;
  };
  const Eigen::Vector3d first = placed({a, b, c});
  const Eigen::Vector3d second =
      placed({a + std::numbers::pi, std::numbers::pi - b, c + std::numbers::pi});
  const Eigen::Vector3d& best =
      (first - near).squaredNorm() <= (second - near).squaredNorm() ? first : second;
  return best * (180 / std::numbers::pi);
}

}  // namespace swh::motion
