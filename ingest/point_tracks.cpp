// C3D markers and BVH joints to positions in metres.
#include "ingest/point_tracks.hpp"

#include "core/error.hpp"

namespace swh::ingest {

PointTracks point_tracks(const C3dFile& file) {
  double scale = 0;
  if (file.point_units == "mm" || file.point_units.empty()) scale = 0.001;
  if (file.point_units == "cm") scale = 0.01;
  if (file.point_units == "m") scale = 1;
  if (scale == 0) {
    throw Error(Errc::unsupported, "POINT:UNITS is \"" + file.point_units + "\"",
                ErrorPosition::of(file.source), "swh reads marker positions in mm, cm or m");
  }
  PointTracks t;
  t.source = file.source;
  t.rate_hz = file.point_rate;
  t.frames = static_cast<std::size_t>(file.frame_count);
  t.labels = file.point_labels;
  t.positions.resize(t.frames * t.labels.size());
  t.seen.resize(t.positions.size());
  for (std::size_t f = 0; f < t.frames; ++f) {
    for (std::size_t p = 0; p < t.labels.size(); ++p) {
      const auto frame = static_cast<std::int64_t>(f);
      const std::array<float, 3> x = file.point(frame, p);
      t.positions[t.index(f, p)] = {x[0] * scale, x[1] * scale, x[2] * scale};
      t.seen[t.index(f, p)] = file.valid(frame, p);
    }
  }
  return t;
}

PointTracks point_tracks(const motion::BvhMotion& motion, double metres_per_unit) {
  PointTracks t;
  t.source = motion.source;
  t.rate_hz = motion.frame_rate();
  t.frames = motion.frame_count;
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const motion::BvhJoint& joint = motion.joints[j];
    // End sites are named after the joint they end.
    t.labels.push_back(joint.end_site && joint.parent >= 0
                           ? motion.joints[static_cast<std::size_t>(joint.parent)].name + "_End"
                           : joint.name);
  }
  t.positions.resize(t.frames * t.labels.size());
  t.seen.assign(t.positions.size(), true);
  motion::BvhPose pose;
  for (std::size_t f = 0; f < t.frames; ++f) {
    motion::forward_kinematics(motion, f, pose);
    for (std::size_t j = 0; j < t.labels.size(); ++j) {
      const Eigen::Vector3d& x = pose.positions[j];
      t.positions[t.index(f, j)] = {x.x() * metres_per_unit, x.y() * metres_per_unit,
                                    x.z() * metres_per_unit};
    }
  }
  return t;
}

}  // namespace swh::ingest
