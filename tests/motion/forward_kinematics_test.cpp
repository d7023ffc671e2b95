// Forward kinematics: bone lengths kept through a CMU capture (Debian's assimp-testmodels), a
// two-bone arm against hand-computed poses, and the order in which rotation channels compose.
#include "motion/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "swh/error.hpp"

namespace swh::motion {
namespace {

using formats::BvhChannel;
using formats::BvhMotion;
using formats::parse_bvh;
using formats::read_bvh;

const std::string kAssimp = "/usr/share/assimp/models/BVH/";

#define REQUIRE_FILE(path)            \
  if (!std::filesystem::exists(path)) \
  GTEST_SKIP() << (path) << " is absent (Debian's assimp-testmodels): skipped"

TEST(ForwardKinematics, BonesKeepTheirLengthsThroughTheMotion) {
  REQUIRE_FILE(kAssimp + "01_01.bvh");
  BvhMotion m = read_bvh(kAssimp + "01_01.bvh");
  BvhPose pose;
  for (std::size_t frame : {std::size_t{0}, m.frame_count / 2, m.frame_count - 1}) {
    forward_kinematics(m, frame, pose);
    for (std::size_t j = 1; j < m.joints.size(); ++j) {
      double bone =
          (pose.positions[j] - pose.positions[static_cast<std::size_t>(m.joints[j].parent)]).norm();
      EXPECT_NEAR(bone, m.joints[j].offset.norm(), 1e-9)
          << m.joints[j].name << " at frame " << frame;
    }
  }
  // The root follows its position channels.
  forward_kinematics(m, 10, pose);
  EXPECT_DOUBLE_EQ(pose.positions[0].x(), m.frame(10)[0]);
}

TEST(ForwardKinematics, ATwoBoneArm) {
  BvhMotion arm = parse_bvh(
      "HIERARCHY\nROOT Shoulder\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n JOINT Elbow\n {\n  OFFSET 10 0 0\n  CHANNELS 3 Zrotation "
      "Xrotation Yrotation\n  End Site\n  {\n   OFFSET 5 0 0\n  }\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.5\n1 2 3 90 0 0 0 0 0\n0 0 0 0 0 0 90 0 0\n",
      "arm");
  ASSERT_EQ(arm.joints.size(), 3u);
  BvhPose pose = forward_kinematics(arm, 0);
  // Shoulder at (1,2,3), turned 90° about z: the arm points along +y.
  EXPECT_TRUE(pose.positions[1].isApprox(Eigen::Vector3d(1, 12, 3), 1e-12))
      << pose.positions[1].transpose();
  EXPECT_TRUE(pose.positions[2].isApprox(Eigen::Vector3d(1, 17, 3), 1e-12))
      << pose.positions[2].transpose();
  // Frame 2: only the elbow turns 90° about z.
  pose = forward_kinematics(arm, 1);
  EXPECT_TRUE(pose.positions[1].isApprox(Eigen::Vector3d(10, 0, 0), 1e-12));
  EXPECT_TRUE(pose.positions[2].isApprox(Eigen::Vector3d(10, 5, 0), 1e-12))
      << pose.positions[2].transpose();
  EXPECT_THROW(forward_kinematics(arm, 2), Error);
}

TEST(ForwardKinematics, RotationChannelsComposeInTheirListedOrder) {
  constexpr double k = std::numbers::pi / 180.0;
  std::vector<BvhChannel> zxy = {BvhChannel::z_rotation, BvhChannel::x_rotation,
                                 BvhChannel::y_rotation};
  std::vector<double> angles = {30, 45, 60};
  Eigen::Matrix3d expected = (Eigen::AngleAxisd(30 * k, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(45 * k, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(60 * k, Eigen::Vector3d::UnitY()))
                                 .toRotationMatrix();
  EXPECT_TRUE(bvh_rotation(zxy, angles).toRotationMatrix().isApprox(expected, 1e-12));
  std::vector<BvhChannel> xyz = {BvhChannel::x_rotation, BvhChannel::y_rotation,
                                 BvhChannel::z_rotation};
  Eigen::Matrix3d other = (Eigen::AngleAxisd(30 * k, Eigen::Vector3d::UnitX()) *
                           Eigen::AngleAxisd(45 * k, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(60 * k, Eigen::Vector3d::UnitZ()))
                              .toRotationMatrix();
  EXPECT_TRUE(bvh_rotation(xyz, angles).toRotationMatrix().isApprox(other, 1e-12));
  EXPECT_FALSE(expected.isApprox(other, 1e-3)) << "the order matters";
}

}  // namespace
}  // namespace swh::motion
