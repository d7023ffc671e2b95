// Synthetic gestures on a real CMU skeleton: the hand moves fastest at the stroke, which meets
// the pitch accent within the recorded jitter; gesture kinds follow content and function.
#include "simulate/motion.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "motion/forward_kinematics.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

const std::string kCmu = "/usr/share/assimp/models/BVH/01_01.bvh";

std::vector<PhraseCue> cues() {
  return {{0.5, 1.5, 1.0, "c1", {"contrast"}},
          {2.0, 3.2, 2.8, "c2", {"correct-error", "reminder"}},
          {3.8, 4.6, 4.3, "c3", {}}};
}

TEST(Motion, StrokesPeakOnTheAccents) {
  if (!std::filesystem::exists(kCmu)) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
  formats::BvhMotion skeleton = formats::read_bvh(kCmu);
  SimulatedMotion motion = perform_gestures(skeleton, 5.5, cues(), 3);
  EXPECT_EQ(motion.bvh.frame_count, 660u);
  EXPECT_NEAR(motion.bvh.frame_rate(), 120.0, 1e-9);
  ASSERT_EQ(motion.gestures.size(), 3u);
  EXPECT_EQ(motion.gestures[2].gesture_class, GestureClass::descriptive)
      << "no function: only the content can shape it";
  motion::BvhPose pose;
  for (const GestureTruth& g : motion.gestures) {
    EXPECT_LE(std::fabs(g.jitter_s), 0.04);
    EXPECT_NEAR(g.stroke_peak_s, cues()[static_cast<std::size_t>(g.phrase)].accent_s + g.jitter_s,
                1e-12);
    EXPECT_LT(g.preparation_start_s, g.stroke_start_s);
    EXPECT_LT(g.stroke_end_s, g.hold_end_s);
    EXPECT_LT(g.hold_end_s, g.retraction_end_s);
    int hand = motion.bvh.joint_index(g.arm == "right" ? "RightHand" : "LeftHand");
    ASSERT_GE(hand, 0);
    // The hand's speed over the gesture: its maximum is the stroke's effort peak.
    double best_speed = 0, best_time = 0;
    std::size_t first = static_cast<std::size_t>(g.preparation_start_s * kMotionRate) + 1;
    std::size_t last = std::min(motion.bvh.frame_count - 2,
                                static_cast<std::size_t>(g.retraction_end_s * kMotionRate));
    for (std::size_t f = first; f <= last; ++f) {
      forward_kinematics(motion.bvh, f - 1, pose);
      Eigen::Vector3d before = pose.positions[static_cast<std::size_t>(hand)];
      forward_kinematics(motion.bvh, f + 1, pose);
      double speed =
          (pose.positions[static_cast<std::size_t>(hand)] - before).norm() * kMotionRate / 2;
      if (speed > best_speed) {
        best_speed = speed;
        best_time = static_cast<double>(f) / kMotionRate;
      }
    }
    EXPECT_NEAR(best_time, g.stroke_peak_s, 1.5 / kMotionRate)
        << "gesture " << g.phrase << " (" << kGestureClassNames[g.gesture_class] << ")";
  }
  // The same seed gives the same motion; another seed other jitters.
  EXPECT_EQ(perform_gestures(skeleton, 5.5, cues(), 3).bvh.values, motion.bvh.values);
  EXPECT_NE(perform_gestures(skeleton, 5.5, cues(), 4).gestures[0].jitter_s,
            motion.gestures[0].jitter_s);
}

TEST(Motion, NeedsACmuStyleSkeleton) {
  formats::BvhMotion tiny = formats::parse_bvh(
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation "
      "Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\n",
      "tiny");
  EXPECT_THROW(perform_gestures(tiny, 1.0, cues(), 1), Error);
}

}  // namespace
}  // namespace swh::simulate
