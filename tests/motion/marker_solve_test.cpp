// The marker solver against simulated truth: the capture simulator's skeleton motion (a CMU
// skeleton gesturing, simulate/motion.hpp) and the Plug-in Gait markers it tapes on it (0.4 mm
// noise, occlusion gaps, simulate/markers.hpp), solved without that motion and compared with
// it; and the pieces: channels from rotations, marker sets from files.
#include "motion/marker_solve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <random>

#include "formats/point_tracks.hpp"
#include "motion/forward_kinematics.hpp"
#include "motion/subject_calibration.hpp"
#include "prosody/effort.hpp"
#include "prosody/gestures.hpp"
#include "simulate/markers.hpp"
#include "simulate/motion.hpp"
#include "swh/error.hpp"

namespace swh::motion {
namespace {

const std::string kCmu = "/usr/share/assimp/models/BVH/01_01.bvh";

std::vector<simulate::PhraseCue> phrases(double duration_s) {
  std::vector<simulate::PhraseCue> out;
  for (double t = 0.6; t + 1.2 < duration_s; t += 1.7)
    out.push_back({t, t + 1.2, t + 0.6, "key" + std::to_string(out.size()), {"contrast"}});
  return out;
}

struct Simulated {
  formats::BvhMotion skeleton;
  simulate::SimulatedMotion truth;
  simulate::SimulatedMarkers markers;
  MarkerFrames frames;
};

Simulated simulate_take(double duration_s, std::uint64_t seed) {
  Simulated s;
  s.skeleton = formats::read_bvh(kCmu);
  s.truth = simulate::perform_gestures(s.skeleton, duration_s, phrases(duration_s), seed);
  s.markers = simulate::place_markers(s.truth.bvh, 1, seed);
  s.frames = marker_frames(formats::point_tracks(s.markers.c3d), plug_in_gait_full_body());
  return s;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

#define REQUIRE_CMU() \
  if (!std::filesystem::exists(kCmu)) GTEST_SKIP() << "assimp-testmodels is absent: skipped"

TEST(MarkerSolve, ASimulatedTakeSolvedWithoutItsSkeletonMeetsIt) {
  REQUIRE_CMU();
  const Simulated s = simulate_take(20, 7);
  ASSERT_FALSE(s.markers.gaps.empty());
  const Calibration c = calibrate_subject(s.skeleton, plug_in_gait_full_body(), s.frames);
  const double truth_scale = s.markers.millimetres_per_unit;
  EXPECT_NEAR(c.subject.mm_per_unit, truth_scale, 0.01 * truth_scale);
  ASSERT_FALSE(c.segments.empty());
  for (const SegmentLength& l : c.segments) {
    const int j = s.skeleton.joint_index(l.to);
    const double truth = s.skeleton.joints[static_cast<std::size_t>(j)].offset.norm() * truth_scale;
    EXPECT_NEAR(l.length_mm, truth, 5) << l.from << "-" << l.to;
  }
  const SolvedTake solved = solve_take(c.subject, s.skeleton, s.frames);
  EXPECT_LE(solved.rms_mm, 1.5);
  ASSERT_EQ(solved.bvh.frame_count, s.truth.bvh.frame_count);

  // Every joint the markers decide, in every frame, the gaps' too.
  std::vector<bool> decided(s.skeleton.joints.size(), false);
  for (int segment : c.subject.segments)
    for (int j = segment; j >= 0; j = s.skeleton.joints[static_cast<std::size_t>(j)].parent)
      decided[static_cast<std::size_t>(j)] = true;
  std::vector<double> errors;
  BvhPose truth, mine;
  for (std::size_t f = 0; f < s.frames.frames; ++f) {
    forward_kinematics(s.truth.bvh, f, truth);
    forward_kinematics(solved.bvh, f, mine);
    for (std::size_t j = 0; j < decided.size(); ++j)
      if (decided[j])
        errors.push_back(
            (truth.positions[j] * truth_scale - mine.positions[j] * solved.mm_per_unit).norm());
  }
  double mean = 0;
  for (double e : errors) mean += e;
  mean /= static_cast<double>(errors.size());
  EXPECT_LE(mean, 10);
  EXPECT_LE(percentile(errors, 0.99), 25);

  // No joint turns by more than 90° from one frame to the next.
  for (std::size_t f = 1; f < s.frames.frames; ++f) {
    forward_kinematics(solved.bvh, f - 1, truth);
    forward_kinematics(solved.bvh, f, mine);
    for (std::size_t j = 0; j < decided.size(); ++j)
      ASSERT_LT(truth.orientations[j].angularDistance(mine.orientations[j]), std::numbers::pi / 2)
          << s.skeleton.joints[j].name << " at frame " << f;
  }

  // The gestures proposed from the solved skeleton are those of the true one.
  const auto gestures = [](const formats::BvhMotion& m, double metres_per_unit) {
    return prosody::propose_gestures(prosody::motion_effort(joint_tracks(m, metres_per_unit)));
  };
  const auto from_truth = gestures(s.truth.bvh, truth_scale / 1000);
  const auto from_solved = gestures(solved.bvh, solved.mm_per_unit / 1000);
  ASSERT_FALSE(from_truth.empty());
  ASSERT_EQ(from_solved.size(), from_truth.size());
  for (std::size_t g = 0; g < from_truth.size(); ++g) {
    EXPECT_EQ(from_solved[g].side, from_truth[g].side) << g;
    EXPECT_NEAR(from_solved[g].stroke_peak_s, from_truth[g].stroke_peak_s, 0.020) << g;
  }
}

TEST(MarkerSolve, EachFrameReportsItsResidualAndConfidence) {
  REQUIRE_CMU();
  const Simulated s = simulate_take(6, 11);
  const Calibration c = calibrate_subject(s.skeleton, plug_in_gait_full_body(), s.frames);
  const SolvedTake solved = solve_take(c.subject, s.skeleton, s.frames);
  ASSERT_EQ(solved.frames.size(), s.frames.frames);
  ASSERT_EQ(solved.marker_rms_mm.size(), s.frames.markers);
  for (const simulate::OcclusionGap& gap : s.markers.gaps) {
    const FrameFit& hidden = solved.frames[static_cast<std::size_t>(gap.first_frame)];
    EXPECT_LT(hidden.seen, static_cast<int>(s.frames.markers));
    EXPECT_LT(hidden.confidence, solved.frames[0].confidence);
  }
  for (const FrameFit& f : solved.frames) {
    EXPECT_GT(f.confidence, 0.8);
    EXPECT_LT(f.rms_mm, 2);
  }
}

// A marker re-taped between takes: the take solved with the other take's calibration finds it,
// places it again, and solves as well as with its own.
TEST(MarkerSolve, AMarkerMovedSinceTheCalibrationIsFoundAndPlacedAgain) {
  REQUIRE_CMU();
  const Simulated calibration_take = simulate_take(8, 21);
  const Calibration c = calibrate_subject(calibration_take.skeleton, plug_in_gait_full_body(),
                                          calibration_take.frames);
  Simulated s = simulate_take(8, 22);
  EXPECT_TRUE(solve_take(c.subject, s.skeleton, s.frames).moved.empty())
      << "nothing moved: nothing found";

  // LELB slid 25 mm along the forearm, in its segment's frame.
  const std::size_t marker = static_cast<std::size_t>(s.markers.c3d.point_index("LELB"));
  const std::size_t forearm = static_cast<std::size_t>(s.truth.bvh.joint_index("LeftForeArm"));
  const Eigen::Vector3d slide(25, 0, 0);
  BvhPose pose;
  for (std::size_t f = 0; f < s.frames.frames; ++f) {
    forward_kinematics(s.truth.bvh, f, pose);
    const Eigen::Vector3d w = pose.orientations[forearm] * slide;
    if (!s.markers.c3d.valid(static_cast<std::int64_t>(f), marker)) continue;
    float* p = &s.markers.c3d.positions[3 * (f * s.markers.c3d.point_count() + marker)];
    p[0] += static_cast<float>(w.x());
    p[1] += static_cast<float>(-w.z());
    p[2] += static_cast<float>(w.y());
  }
  s.frames = marker_frames(formats::point_tracks(s.markers.c3d), plug_in_gait_full_body());
  const SolvedTake solved = solve_take(c.subject, s.skeleton, s.frames);
  ASSERT_EQ(solved.moved.size(), 1u);
  EXPECT_EQ(solved.moved[0].label, "LELB");
  EXPECT_NEAR(solved.moved[0].moved_mm, 25, 3);
  EXPECT_GT(solved.moved[0].rms_mm, 3);
  EXPECT_LE(solved.rms_mm, 1.5);
  EXPECT_LE(solved.marker_rms_mm[marker], 1.5);
}

TEST(MarkerSolve, ATakeWithoutTheSetsMarkersNamesThem) {
  REQUIRE_CMU();
  Simulated s = simulate_take(2, 3);
  PointTracks tracks = formats::point_tracks(s.markers.c3d);
  tracks.labels[3] = "Sub:XYZ";  // RBHD
  tracks.labels[9] = "LSHOULDER";
  try {
    marker_frames(tracks, plug_in_gait_full_body());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::invalid_argument);
    EXPECT_NE(e.message().find("RBHD, LSHO"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("2 of the 35"), std::string::npos) << e.message();
  }
  // A subject's prefix and the label's case are not the label.
  tracks.labels[3] = "Sub:rbhd";
  tracks.labels[9] = "Sub:LSHO";
  EXPECT_EQ(marker_frames(tracks, plug_in_gait_full_body()).markers, 35u);
  // Two subjects: one must be chosen.
  PointTracks two = tracks;
  for (std::string& l : two.labels)
    if (l.find(':') == std::string::npos) l = "Sub:" + l;
  const std::size_t one = two.labels.size();
  for (std::size_t p = 0; p < one; ++p) two.labels.push_back("Other:" + two.labels[p].substr(4));
  two.positions.clear();
  two.seen.clear();
  for (std::size_t f = 0; f < two.frames; ++f)
    for (int copy = 0; copy < 2; ++copy)
      for (std::size_t p = 0; p < one; ++p) {
        two.positions.push_back(tracks.positions[tracks.index(f, p)]);
        two.seen.push_back(tracks.seen[tracks.index(f, p)]);
      }
  try {
    marker_frames(two, plug_in_gait_full_body());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("Other, Sub"), std::string::npos) << e.message();
  }
  EXPECT_EQ(marker_frames(two, plug_in_gait_full_body(), LabUp::z, "Other").markers, 35u);
}

TEST(MarkerSet, AFilePlacesMarkersAndStiffensJoints) {
  const MarkerSet set = parse_marker_set(
      "# a small set\n"
      "LFHD Head 2 15 25 25   # the forehead\n"
      "c7 Neck\n"
      "\n"
      "T10 Spine 0.5\n"
      "stiffen LeftShoulder 10000\n",
      "small.markers");
  ASSERT_EQ(set.markers.size(), 3u);
  EXPECT_EQ(set.markers[0].weight, 2);
  ASSERT_TRUE(set.markers[0].nominal_mm.has_value());
  EXPECT_EQ(*set.markers[0].nominal_mm, Eigen::Vector3d(15, 25, 25));
  EXPECT_EQ(set.markers[1].label, "C7");
  EXPECT_FALSE(set.markers[1].nominal_mm.has_value());
  EXPECT_EQ(set.markers[2].weight, 0.5);
  ASSERT_EQ(set.stiff_joints.size(), 1u);
  EXPECT_EQ(set.stiff_joints[0].joint, "LeftShoulder");
}

TEST(MarkerSet, BadLinesAreNamedByTheirNumber) {
  const auto line_of = [](const std::string& text) {
    try {
      parse_marker_set(text, "bad.markers");
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Errc::parse_error);
      EXPECT_EQ(e.where().source, "bad.markers");
      return e.where().line.value_or(0);
    }
    return -1;
  };
  EXPECT_EQ(line_of("LFHD Head\nRFHD\n"), 2);
  EXPECT_EQ(line_of("LFHD Head 0\n"), 1);
  EXPECT_EQ(line_of("LFHD Head 1 2 x 3\n"), 1);
  EXPECT_EQ(line_of("LFHD Head 1 2 inf 3\n"), 1);
  EXPECT_EQ(line_of("LFHD Head\n# note\nlfhd Neck\n"), 3) << "placed twice";
  EXPECT_EQ(line_of("stiffen Head\n"), 1);
  EXPECT_EQ(line_of("# nothing\n"), 0) << "a set without markers names only its file";
}

TEST(MarkerSet, SegmentsMustBeJointsOfTheSkeleton) {
  REQUIRE_CMU();
  const formats::BvhMotion skeleton = formats::read_bvh(kCmu);
  EXPECT_NO_THROW(check_segments(plug_in_gait_full_body(), skeleton));
  try {
    check_segments(parse_marker_set("LFHD Skull\n", "mine.markers"), skeleton);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("'Skull'"), std::string::npos) << e.message();
    EXPECT_NE(e.hint().find("LeftForeArm"), std::string::npos) << e.hint();
  }
}

TEST(BodyModel, ChannelsGiveBackTheRotationNearestTheLastFrame) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-170, 170);
  using formats::BvhChannel;
  const std::vector<std::vector<BvhChannel>> orders = {
      {BvhChannel::z_rotation, BvhChannel::y_rotation, BvhChannel::x_rotation},
      {BvhChannel::x_position, BvhChannel::y_position, BvhChannel::z_position,
       BvhChannel::z_rotation, BvhChannel::x_rotation, BvhChannel::y_rotation},
      {BvhChannel::x_rotation, BvhChannel::y_rotation, BvhChannel::z_rotation}};
  for (const std::vector<BvhChannel>& channels : orders) {
    std::vector<BvhChannel> rotations;
    for (BvhChannel c : channels)
      if (c >= BvhChannel::x_rotation) rotations.push_back(c);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d truth(angle(rng), angle(rng) / 2.5, angle(rng));
      const Eigen::Quaterniond q = bvh_rotation(rotations, {truth.data(), 3});
      // Near the angles they came from, the channels are those angles.
      const Eigen::Vector3d near =
          rotation_channels_near(q, channels, truth + Eigen::Vector3d(3, -2, 4));
      EXPECT_LT((near - truth).norm(), 1e-6) << truth.transpose() << " -> " << near.transpose();
      // Anywhere, they give the same rotation.
      const Eigen::Vector3d any =
          rotation_channels_near(q, channels, Eigen::Vector3d(400, 0, -300));
      EXPECT_LT(bvh_rotation(rotations, {any.data(), 3}).angularDistance(q), 1e-9);
    }
  }
  EXPECT_THROW(rotation_channels_near(
                   Eigen::Quaterniond::Identity(),
                   {BvhChannel::z_rotation, BvhChannel::z_rotation, BvhChannel::x_rotation},
                   Eigen::Vector3d::Zero()),
               Error);
}

}  // namespace
}  // namespace swh::motion
