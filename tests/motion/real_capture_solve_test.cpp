// The marker solver on real captures, each with the marker set its lab taped: Debian dart-doc's
// Vicon takes (53 markers), A.R.T.'s bodies (segments written as three points, or as their
// origins only), c3d.org's gait clusters (lower body, full body). No truth: what must hold is
// what a studio checks — the markers met (residual RMS within 10 mm), bones that keep the
// length the calibration found, no joint flipping between frames, and hands carried smoothly
// through their markers' gaps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "formats/c3d.hpp"
#include "formats/point_tracks.hpp"
#include "motion/forward_kinematics.hpp"
#include "motion/marker_solve.hpp"
#include "motion/subject_calibration.hpp"

namespace swh::motion {
namespace {

const std::string kCmu = "/usr/share/assimp/models/BVH/01_01.bvh";

struct RealTake {
  const char* name;
  std::string c3d;
  const char* marker_set;  // in fixtures/marker-sets
  const char* subject;
  std::vector<const char*> hands;  // the joints whose smoothness through gaps is checked
  friend void PrintTo(const RealTake& take, std::ostream* out) { *out << take.name; }
};

const std::string kShared = SWH_SHARED_FIXTURES "/c3d/";
const std::string kDart = "/usr/share/doc/dart/data/c3d/";

class RealCapture : public ::testing::TestWithParam<RealTake> {};

TEST_P(RealCapture, SolvesWithinTenMillimetresOnABodyThatKeepsItsShape) {
  const RealTake& take = GetParam();
  if (!std::filesystem::exists(take.c3d) || !std::filesystem::exists(kCmu))
    GTEST_SKIP() << take.c3d << " or " << kCmu
                 << " is absent (../shared/fixtures, dart-doc, assimp-testmodels): skipped";
  const formats::BvhMotion skeleton = formats::read_bvh(kCmu);
  const MarkerSet set =
      read_marker_set(std::string(SWH_PROJECT_FIXTURES "/marker-sets/") + take.marker_set);
  const MarkerFrames frames = marker_frames(formats::point_tracks(formats::read_c3d(take.c3d)), set,
                                            LabUp::z, take.subject);
  const Calibration calibration = calibrate_subject(skeleton, set, frames);
  const SolvedTake solved =
      solve_take(calibration.subject, skeleton, frames, {}, calibration.poses);
  EXPECT_LE(solved.rms_mm, 10) << take.name;
  ASSERT_EQ(solved.bvh.frame_count, static_cast<std::int64_t>(frames.frames));

  // Every bone keeps its length through the take, frame by frame in the written skeleton, and
  // that length is the one the calibration found: the BVH carries the performer's body.
  std::vector<double> sum(skeleton.joints.size()), sum_squares(skeleton.joints.size());
  std::vector<double> calibrated(skeleton.joints.size(), -1);
  for (const SegmentLength& s : calibration.segments)
    calibrated[static_cast<std::size_t>(skeleton.joint_index(s.to))] = s.length_mm;
  BvhPose previous, pose;
  double farthest_from_calibration = 0;
  for (std::size_t f = 0; f < frames.frames; ++f) {
    forward_kinematics(solved.bvh, f, pose);
    for (std::size_t j = 1; j < skeleton.joints.size(); ++j) {
      const auto parent = static_cast<std::size_t>(skeleton.joints[j].parent);
      const double length =
          (pose.positions[j] - pose.positions[parent]).norm() * solved.mm_per_unit;
      sum[j] += length;
      sum_squares[j] += length * length;
      if (calibrated[j] >= 0)
        farthest_from_calibration =
            std::max(farthest_from_calibration, std::fabs(length - calibrated[j]));
    }
  }
  const auto n = static_cast<double>(frames.frames);
  for (std::size_t j = 1; j < skeleton.joints.size(); ++j)
    EXPECT_LE(std::sqrt(std::max(0.0, sum_squares[j] / n - sum[j] * sum[j] / (n * n))), 2.0)
        << take.name << ": " << skeleton.joints[j].name;
  ASSERT_FALSE(calibration.segments.empty());
  EXPECT_LE(farthest_from_calibration, 2.0) << take.name;

  // No joint turns by more than 90° from one frame to the next.
  forward_kinematics(solved.bvh, 0, previous);
  double largest_turn = 0;
  std::string where;
  for (std::size_t f = 1; f < frames.frames; ++f) {
    forward_kinematics(solved.bvh, f, pose);
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
      const double turn = previous.orientations[j].angularDistance(pose.orientations[j]);
      if (turn > largest_turn) {
        largest_turn = turn;
        where = skeleton.joints[j].name + " at frame " + std::to_string(f);
      }
    }
    std::swap(previous, pose);
  }
  EXPECT_LT(largest_turn, std::numbers::pi / 2) << take.name << ": " << where;

  // A hand through its markers' gaps moves no more abruptly than it does where they are seen:
  // its acceleration in a gap within that of the seen frames' 99th percentile, twice over.
  for (const char* hand : take.hands) {
    const int joint = skeleton.joint_index(hand);
    ASSERT_GE(joint, 0) << hand;
    std::vector<std::size_t> on_hand;
    for (std::size_t m = 0; m < calibration.subject.segments.size(); ++m)
      if (calibration.subject.segments[m] == joint) on_hand.push_back(m);
    ASSERT_FALSE(on_hand.empty()) << hand;
    std::vector<Eigen::Vector3d> path(frames.frames);
    for (std::size_t f = 0; f < frames.frames; ++f) {
      forward_kinematics(solved.bvh, f, pose);
      path[f] = pose.positions[static_cast<std::size_t>(joint)] * solved.mm_per_unit;
    }
    std::vector<double> seen_acceleration;
    double gap_acceleration = 0;
    std::size_t gap_frames = 0;
    for (std::size_t f = 1; f + 1 < frames.frames; ++f) {
      const double a = (path[f + 1] - 2 * path[f] + path[f - 1]).norm();
      const bool hidden = std::none_of(on_hand.begin(), on_hand.end(),
                                       [&](std::size_t m) { return frames.seen_in(f)[m] != 0; });
      if (hidden) {
        gap_acceleration = std::max(gap_acceleration, a);
        ++gap_frames;
      } else {
        seen_acceleration.push_back(a);
      }
    }
    std::sort(seen_acceleration.begin(), seen_acceleration.end());
    const double usual = seen_acceleration[seen_acceleration.size() * 99 / 100];
    EXPECT_LE(gap_acceleration, 2 * usual)
        << take.name << ": " << hand << " over " << gap_frames << " hidden frames";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Takes, RealCapture,
    ::testing::Values(
        RealTake{
            "dart_squat", kDart + "squat.c3d", "vicon-53.markers", "", {"LeftHand", "RightHand"}},
        RealTake{"dart_nick_freeform",
                 kDart + "nick_freeform_001.c3d",
                 "vicon-53.markers",
                 "",
                 {"LeftHand", "RightHand"}},
        RealTake{"art_human_real",
                 kShared + "ART-Human_real.c3d",
                 "art-human.markers",
                 "",
                 {"LeftHand", "RightHand"}},
        RealTake{"art_two_persons_first",
                 kShared + "ART-Human_2persons_integer.c3d",
                 "art-human.markers",
                 "Human1",
                 {"LeftHand", "RightHand"}},
        RealTake{"art_two_persons_second",
                 kShared + "ART-Human_2persons_integer.c3d",
                 "art-human.markers",
                 "Human2",
                 {"LeftHand", "RightHand"}},
        RealTake{"art_hands_origins",
                 kShared + "ART-Human_hands_real_no6dof.c3d",
                 "art-human-origins.markers",
                 "",
                 {"LeftHand", "RightHand"}},
        RealTake{"art_tools_origins",
                 kShared + "ART-Human_tools_integer_6dofLimbs.c3d",
                 "art-human-origins.markers",
                 "Human3",
                 {"LeftHand", "RightHand"}},
        RealTake{
            "gait_lower_body", kShared + "Eb015pr.c3d", "gait-lower-body-clusters.markers", "", {}},
        RealTake{"gait_full_body",
                 kShared + "pc_real.c3d",
                 "gait-full-body-clusters.markers",
                 "",
                 {"LeftForeArm", "RightForeArm"}}),
    [](const ::testing::TestParamInfo<RealTake>& row) { return std::string(row.param.name); });

}  // namespace
}  // namespace swh::motion
