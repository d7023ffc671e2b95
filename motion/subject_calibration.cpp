#include "motion/subject_calibration.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "swh/error.hpp"

namespace swh::motion {
namespace {

// Weights of the priors, in mm² per mm² of departure (one frame's one coordinate weighs 1), so
// that any bone or offset the take's motion determines is decided by its frames. Where the
// motion cannot tell a bone's length from its markers' places, a nominal place the marker set
// gives outweighs the first guess of the body's size; a marker without one is left to the data.
constexpr double kScalePrior = 1;
constexpr double kDirectionPrior = 10;
constexpr double kNominalPrior = 100;
constexpr double kGuessPrior = 0.01;

// mm per template unit that stands the template as tall as the seen markers: the first guess.
double height_scale(const formats::BvhMotion& skeleton, const MarkerFrames& frames,
                    const std::vector<std::size_t>& used) {
  const BodyModel unit = body_model_of(skeleton, 1.0);
  WorldPose world;
  world_pose(unit, BodyPose::rest(unit), world);
  double low = 1e300, high = -1e300;
  for (const Eigen::Vector3d& p : world.positions) {
    low = std::min(low, p.y());
    high = std::max(high, p.y());
  }
  const std::size_t f = used[used.size() / 2];
  double seen_low = 1e300, seen_high = -1e300;
  for (std::size_t m = 0; m < frames.markers; ++m) {
    if (!frames.seen_in(f)[m]) continue;
    seen_low = std::min(seen_low, frames.frame(f)[m].y());
    seen_high = std::max(seen_high, frames.frame(f)[m].y());
  }
  return high > low && seen_high > seen_low ? (seen_high - seen_low) / (high - low) : 1.0;
}

std::vector<std::size_t> frames_to_use(const MarkerFrames& frames,
                                       const CalibrationOptions& options) {
  std::vector<std::size_t> good;
  for (std::size_t f = 0; f < frames.frames; ++f) {
    std::size_t seen = 0;
    for (std::size_t m = 0; m < frames.markers; ++m) seen += frames.seen_in(f)[m] ? 1 : 0;
    if (static_cast<double>(seen) >= options.min_seen_share * static_cast<double>(frames.markers))
      good.push_back(f);
  }
  const std::size_t wanted = static_cast<std::size_t>(std::max(1, options.max_frames));
  if (good.size() <= wanted) return good;
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < wanted; ++k) used.push_back(good[k * good.size() / wanted]);
  return used;
}

// The linear step: the bones and the markers' offsets that best fit the held poses, each
// frame's root translation eliminated (the markers centred on their weighted mean). With
// `one_scale`, the bones are the template's all scaled alike (one column); else each bone is
// its own offset (three columns), drawn toward the template's direction at the body's scale.
void fit_body(Subject& subject, const std::vector<Eigen::Vector3d>& nominal,
              const std::vector<double>& nominal_weight, const MarkerFrames& frames,
              const std::vector<std::size_t>& used, const std::vector<BodyPose>& poses,
              bool one_scale, double scale_prior) {
  BodyModel& body = subject.body;
  const std::size_t markers = subject.segments.size();
  // Columns: the bones (one for all, or three each), then three per marker.
  std::vector<Eigen::Index> bone_column(body.size(), -1);
  Eigen::Index bones = 0;
  for (int segment : subject.segments)
    for (int j = segment; body.parents[static_cast<std::size_t>(j)] >= 0;
         j = body.parents[static_cast<std::size_t>(j)]) {
      const std::size_t jj = static_cast<std::size_t>(j);
      if (bone_column[jj] >= 0 || body.template_offsets[jj].norm() == 0) continue;
      bone_column[jj] = one_scale ? 0 : bones;
      bones = one_scale ? 1 : bones + 3;
    }
  const Eigen::Index n = bones + 3 * static_cast<Eigen::Index>(markers);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd S(3, n);
  WorldPose world;
  std::vector<Eigen::Index> columns;
  std::vector<Eigen::Vector3d> vectors;
  // The marker's position gains `v` per unit of column `c`.
  const auto add = [&](Eigen::Index c, const Eigen::Vector3d& v) {
    const auto same = std::find(columns.begin(), columns.end(), c);
    if (same != columns.end()) {
      vectors[static_cast<std::size_t>(same - columns.begin())] += v;
    } else {
      columns.push_back(c);
      vectors.push_back(v);
    }
  };
  for (std::size_t k = 0; k < used.size(); ++k) {
    const std::size_t f = used[k];
    world_pose(body, poses[k], world);
    S.setZero();
    Eigen::Vector3d observed_sum = Eigen::Vector3d::Zero();
    double weight_sum = 0;
    for (std::size_t m = 0; m < markers; ++m) {
      if (!frames.seen_in(f)[m]) continue;
      columns.clear();
      vectors.clear();
      const int segment = subject.segments[m];
      for (int j = segment; body.parents[static_cast<std::size_t>(j)] >= 0;
           j = body.parents[static_cast<std::size_t>(j)]) {
        const std::size_t jj = static_cast<std::size_t>(j);
        if (bone_column[jj] < 0) continue;
        const Eigen::Matrix3d& parent = world.rotations[static_cast<std::size_t>(body.parents[jj])];
        if (one_scale) {
          add(0, parent * body.template_offsets[jj]);
        } else {
          for (int axis = 0; axis < 3; ++axis) add(bone_column[jj] + axis, parent.col(axis));
        }
      }
      const Eigen::Matrix3d& rotation = world.rotations[static_cast<std::size_t>(segment)];
      for (int axis = 0; axis < 3; ++axis)
        add(bones + 3 * static_cast<Eigen::Index>(m) + axis, rotation.col(axis));
      const double w = subject.weights[m];
      const Eigen::Vector3d& o = frames.frame(f)[m];
      for (std::size_t r = 0; r < columns.size(); ++r) {
        b(columns[r]) += w * vectors[r].dot(o);
        S.col(columns[r]) += w * vectors[r];
        for (std::size_t c = 0; c < columns.size(); ++c)
          H(columns[r], columns[c]) += w * vectors[r].dot(vectors[c]);
      }
      observed_sum += w * o;
      weight_sum += w;
    }
    if (weight_sum <= 0) continue;
    H.noalias() -= S.transpose() * S / weight_sum;
    b.noalias() -= S.transpose() * observed_sum / weight_sum;
  }
  for (std::size_t j = 0; j < body.size(); ++j) {
    if (bone_column[j] < 0) continue;
    const Eigen::Vector3d& t = body.template_offsets[j];
    if (one_scale) {
      const double weight = kScalePrior * t.squaredNorm();
      H(0, 0) += weight;
      b(0) += weight * scale_prior;
    } else {
      // Its length drawn as the body's scale says, its direction as the template's, harder.
      const Eigen::Vector3d u = t.normalized();
      const Eigen::Matrix3d along = u * u.transpose();
      const Eigen::Matrix3d prior =
          kScalePrior * along + kDirectionPrior * (Eigen::Matrix3d::Identity() - along);
      H.block<3, 3>(bone_column[j], bone_column[j]) += prior;
      b.segment<3>(bone_column[j]) += prior * (t * scale_prior);
    }
  }
  for (std::size_t m = 0; m < markers; ++m) {
    const Eigen::Index i = bones + 3 * static_cast<Eigen::Index>(m);
    H.block<3, 3>(i, i).diagonal().array() += nominal_weight[m];
    b.segment<3>(i) += nominal_weight[m] * nominal[m];
  }
  const Eigen::VectorXd x = H.ldlt().solve(b);
  if (one_scale) subject.mm_per_unit = x(0);
  for (std::size_t j = 0; j < body.size(); ++j)
    body.offsets_mm[j] = bone_column[j] < 0 || one_scale
                             ? Eigen::Vector3d(body.template_offsets[j] * subject.mm_per_unit)
                             : Eigen::Vector3d(x.segment<3>(bone_column[j]));
  for (std::size_t m = 0; m < markers; ++m)
    subject.offsets_mm[m] = x.segment<3>(bones + 3 * static_cast<Eigen::Index>(m));
}

// The RMS residual of the markers at their first places on the template scaled by `scale`,
// posed by inverse kinematics in the first frames to use.
double residual_at_scale(Subject subject, const formats::BvhMotion& skeleton, double scale,
                         const MarkerFrames& frames, const std::vector<std::size_t>& used,
                         const IkOptions& options) {
  subject.mm_per_unit = scale;
  subject.body = body_model_of(skeleton, scale);
  IkOptions first = options;
  first.max_iterations = 200;
  InverseKinematics ik(subject, first);
  BodyPose pose;
  double squares = 0;
  int seen = 0;
  const std::size_t sample = std::min<std::size_t>(used.size(), 30);
  for (std::size_t k = 0; k < sample; ++k) {
    const std::size_t f = used[k * used.size() / sample];
    if (k == 0) pose = ik.initial_pose(frames.frame(f), frames.seen_in(f));
    const FrameFit fit = ik.solve(frames.frame(f), frames.seen_in(f), pose, nullptr);
    squares += fit.rms_mm * fit.rms_mm * fit.seen;
    seen += fit.seen;
  }
  return std::sqrt(squares / std::max(1, seen));
}

// The body's size: the alternation below moves it only slowly, as every pose bends to the
// size it was found at, so it is first searched for (golden section, over a third either way
// of the guess from the markers' height).
double search_scale(const Subject& subject, const formats::BvhMotion& skeleton, double guess,
                    const MarkerFrames& frames, const std::vector<std::size_t>& used,
                    const IkOptions& options) {
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double low = std::log(guess / 1.4), high = std::log(guess * 1.4);
  double a = high - golden * (high - low), b = low + golden * (high - low);
  double fa = residual_at_scale(subject, skeleton, std::exp(a), frames, used, options);
  double fb = residual_at_scale(subject, skeleton, std::exp(b), frames, used, options);
  for (int i = 0; i < 14; ++i) {
    if (fa < fb) {
      high = b;
      b = a;
      fb = fa;
      a = high - golden * (high - low);
      fa = residual_at_scale(subject, skeleton, std::exp(a), frames, used, options);
    } else {
      low = a;
      a = b;
      fa = fb;
      b = low + golden * (high - low);
      fb = residual_at_scale(subject, skeleton, std::exp(b), frames, used, options);
    }
  }
  return std::exp((low + high) / 2);
}

}  // namespace

Calibration calibrate_subject(const formats::BvhMotion& skeleton, const MarkerSet& set,
                              const MarkerFrames& frames, const CalibrationOptions& options) {
  check_segments(set, skeleton);
  const std::vector<std::size_t> used = frames_to_use(frames, options);
  if (used.size() < 10) {
    throw Error(Errc::invalid_argument,
                "only " + std::to_string(used.size()) + " frames see " +
                    std::to_string(static_cast<int>(options.min_seen_share * 100)) +
                    "% of the markers: too few to calibrate the performer",
                {},
                "calibrate on a take where the performer's markers are seen, e.g. a range "
                "of motion");
  }
  Calibration out;
  Subject& subject = out.subject;
  subject.marker_set = set.name;
  subject.mm_per_unit = height_scale(skeleton, frames, used);
  subject.body = body_model_of(skeleton, subject.mm_per_unit);
  subject.stiffness.assign(subject.body.size(), 0);
  for (const StiffJoint& s : set.stiff_joints)
    subject.stiffness[static_cast<std::size_t>(subject.body.index(s.joint))] = s.stiffness;
  std::vector<Eigen::Vector3d> nominal;
  std::vector<double> nominal_weight;
  for (const MarkerPlacement& m : set.markers) {
    const int segment = subject.body.index(m.segment);
    subject.labels.push_back(m.label);
    subject.segments.push_back(segment);
    subject.weights.push_back(m.weight);
    Eigen::Vector3d guess = Eigen::Vector3d::Zero();
    if (m.nominal_mm) {
      guess = *m.nominal_mm;
    } else {
      // The middle of the segment's bone: towards its first child.
      for (std::size_t c = 0; c < subject.body.size(); ++c)
        if (subject.body.parents[c] == segment) {
          guess = 0.5 * subject.body.offset_mm(c);
          break;
        }
    }
    nominal.push_back(guess);
    nominal_weight.push_back(m.nominal_mm ? kNominalPrior : kGuessPrior);
    subject.offsets_mm.push_back(guess);
  }

  subject.mm_per_unit =
      search_scale(subject, skeleton, subject.mm_per_unit, frames, used, options.ik);
  subject.body = body_model_of(skeleton, subject.mm_per_unit);
  std::vector<BodyPose> poses(used.size());
  {
    IkOptions first = options.ik;
    first.max_iterations = 200;
    InverseKinematics start(subject, first);
    for (std::size_t k = 0; k < used.size(); ++k) {
      const std::size_t f = used[k];
      if (k == 0) {
        poses[k] = start.initial_pose(frames.frame(f), frames.seen_in(f));
        start.solve(frames.frame(f), frames.seen_in(f), poses[k], nullptr);
      } else {
        poses[k] = poses[k - 1];
        start.solve(frames.frame(f), frames.seen_in(f), poses[k], nullptr);
      }
    }
  }
  const double initial_scale = subject.mm_per_unit;
  double previous_rms = 1e300;
  for (int round = 0; round < options.rounds; ++round) {
    const bool one_scale = round < options.rounds / 3;
    fit_body(subject, nominal, nominal_weight, frames, used, poses, one_scale,
             one_scale ? initial_scale : subject.mm_per_unit);
    InverseKinematics ik(subject, options.ik);
    double squares = 0;
    int seen = 0;
    for (std::size_t k = 0; k < used.size(); ++k) {
      const FrameFit fit =
          ik.solve(frames.frame(used[k]), frames.seen_in(used[k]), poses[k], nullptr);
      squares += fit.rms_mm * fit.rms_mm * fit.seen;
      seen += fit.seen;
    }
    out.rounds = round + 1;
    out.rms_mm = std::sqrt(squares / std::max(1, seen));
    if (!one_scale && previous_rms - out.rms_mm < 1e-4 * previous_rms) break;
    previous_rms = out.rms_mm;
  }

  // What the calibration leaves, marker by marker.
  out.frames_used = static_cast<int>(used.size());
  std::vector<double> squares(subject.segments.size(), 0);
  std::vector<int> counts(subject.segments.size(), 0);
  WorldPose world;
  for (std::size_t k = 0; k < used.size(); ++k) {
    world_pose(subject.body, poses[k], world);
    for (std::size_t m = 0; m < subject.segments.size(); ++m) {
      if (!frames.seen_in(used[k])[m]) continue;
      squares[m] += (marker_position(subject, world, m) - frames.frame(used[k])[m]).squaredNorm();
      ++counts[m];
    }
  }
  for (std::size_t m = 0; m < squares.size(); ++m)
    out.marker_rms_mm.push_back(counts[m] ? std::sqrt(squares[m] / counts[m]) : 0);
  subject.calibrated_rms_mm = out.marker_rms_mm;
  out.poses = std::move(poses);
  const BodyModel& body = subject.body;
  for (std::size_t j = 0; j < body.size(); ++j) {
    if (body.parents[j] < 0 || body.end_sites[j] || body.template_offsets[j].norm() == 0) continue;
    out.segments.push_back({body.names[static_cast<std::size_t>(body.parents[j])], body.names[j],
                            body.offset_mm(j).norm()});
  }
  return out;
}

}  // namespace swh::motion
