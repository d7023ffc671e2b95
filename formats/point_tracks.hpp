// Motion-capture markers (C3D) as core/point_tracks.hpp positions in metres, for the analyses
// that read motion (a skeleton's joints: motion::joint_tracks).
#pragma once

#include "core/point_tracks.hpp"
#include "formats/c3d.hpp"

namespace swh::formats {

// Invalid (occluded) marker samples are not seen. Throws swh::Error (unsupported) for
// POINT:UNITS other than mm, cm or m.
PointTracks point_tracks(const C3dFile& file);

}  // namespace swh::formats
