#include "motion/forward_kinematics.hpp"

#include <numbers>
#include <string>

#include "swh/error.hpp"

namespace swh::motion {

using formats::BvhChannel;
using formats::BvhJoint;
using formats::BvhMotion;

namespace {

bool is_position(BvhChannel c) {
  return c == BvhChannel::x_position || c == BvhChannel::y_position || c == BvhChannel::z_position;
}

}  // namespace

Eigen::Quaterniond bvh_rotation(std::span<const BvhChannel> channels,
                                std::span<const double> values) {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  constexpr double kRadians = std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    Eigen::Vector3d axis;
    switch (channels[i]) {
      case BvhChannel::x_rotation:
        axis = Eigen::Vector3d::UnitX();
        break;
      case BvhChannel::y_rotation:
        axis = Eigen::Vector3d::UnitY();
        break;
      case BvhChannel::z_rotation:
        axis = Eigen::Vector3d::UnitZ();
        break;
      default:
        continue;
    }
    rotation = rotation * Eigen::Quaterniond(Eigen::AngleAxisd(values[i] * kRadians, axis));
  }
  return rotation;
}

void forward_kinematics(const BvhMotion& motion, std::size_t frame, BvhPose& pose) {
  if (frame >= motion.frame_count) {
    throw Error(Errc::invalid_argument, "frame " + std::to_string(frame) + " of a motion with " +
                                            std::to_string(motion.frame_count) + " frames");
  }
  pose.positions.resize(motion.joints.size());
  pose.orientations.resize(motion.joints.size());
  std::span<const double> values = motion.frame(frame);
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    std::span<const double> own = values.subspan(joint.first_channel, joint.channels.size());
    Eigen::Vector3d translation = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (is_position(joint.channels[c]))
        translation[static_cast<int>(joint.channels[c])] += own[c];
    }
    Eigen::Quaterniond local = bvh_rotation(joint.channels, own);
    if (joint.parent < 0) {
      pose.positions[j] = translation;
      pose.orientations[j] = local;
    } else {
      std::size_t p = static_cast<std::size_t>(joint.parent);
      pose.positions[j] = pose.positions[p] + pose.orientations[p] * translation;
      pose.orientations[j] = pose.orientations[p] * local;
    }
  }
}

BvhPose forward_kinematics(const BvhMotion& motion, std::size_t frame) {
  BvhPose pose;
  forward_kinematics(motion, frame, pose);
  return pose;
}

PointTracks joint_tracks(const BvhMotion& motion, double metres_per_unit) {
  PointTracks t;
  t.source = motion.source;
  t.rate_hz = motion.frame_rate();
  t.frames = motion.frame_count;
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    // End sites are named after the joint they end.
    t.labels.push_back(joint.end_site && joint.parent >= 0
                           ? motion.joints[static_cast<std::size_t>(joint.parent)].name + "_End"
                           : joint.name);
  }
  t.positions.resize(t.frames * t.labels.size());
  t.seen.assign(t.positions.size(), true);
  BvhPose pose;
  for (std::size_t f = 0; f < t.frames; ++f) {
    forward_kinematics(motion, f, pose);
    for (std::size_t j = 0; j < t.labels.size(); ++j) {
      const Eigen::Vector3d& x = pose.positions[j];
      t.positions[t.index(f, j)] = {x.x() * metres_per_unit, x.y() * metres_per_unit,
                                    x.z() * metres_per_unit};
    }
  }
  return t;
}

}  // namespace swh::motion
