// C3D markers to positions in metres.
#include "formats/point_tracks.hpp"

#include "swh/error.hpp"

namespace swh::formats {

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

}  // namespace swh::formats
