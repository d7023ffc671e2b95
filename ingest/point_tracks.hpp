// Motion-capture markers (C3D) and skeleton joints (BVH, by forward kinematics) as
// core/point_tracks.hpp positions in metres, for the analyses that read motion.
#pragma once

#include "core/point_tracks.hpp"
#include "motion/bvh.hpp"
#include "ingest/c3d.hpp"

namespace swh::ingest {

// Invalid (occluded) marker samples are not seen. Throws swh::Error (unsupported) for
// POINT:UNITS other than mm, cm or m.
PointTracks point_tracks(const C3dFile& file);

// Every joint and end site, all seen; BVH does not record its length unit, hence
// `metres_per_unit` (centimetres by default, as the simulator and most exporters write).
PointTracks point_tracks(const motion::BvhMotion& motion, double metres_per_unit = 0.01);

}  // namespace swh::ingest
