#include "motion/marker_frames.hpp"

#include "swh/error.hpp"

namespace swh::motion {

MarkerFrames marker_frames(const PointTracks& tracks, const MarkerSet& set, LabUp up,
                           const std::string& subject) {
  const MarkerBinding binding = bind_markers(set, tracks, subject);
  if (!binding.subjects.empty()) {
    std::string names;
    for (const std::string& s : binding.subjects) names += (names.empty() ? "" : ", ") + s;
    throw Error(Errc::invalid_argument, "the take holds the markers of several subjects: " + names,
                ErrorPosition::of(tracks.source), "choose one with --subject");
  }
  if (!binding.missing.empty()) {
    std::string missing;
    for (const std::string& m : binding.missing) missing += (missing.empty() ? "" : ", ") + m;
    throw Error(Errc::invalid_argument,
                "the take lacks " + std::to_string(binding.missing.size()) + " of the " +
                    std::to_string(set.markers.size()) + " markers of " + set.name + ": " + missing,
                ErrorPosition::of(tracks.source),
                "give the marker set its markers were placed by (--marker-set FILE)");
  }
  MarkerFrames out;
  if (!binding.point_of_marker.empty()) {
    const std::string& bound =
        tracks.labels[static_cast<std::size_t>(binding.point_of_marker.front())];
    if (const std::size_t colon = bound.find(':'); colon != std::string::npos)
      out.subject = bound.substr(0, colon);
  }
  out.rate_hz = tracks.rate_hz;
  out.frames = tracks.frames;
  out.markers = set.markers.size();
  out.positions_mm.resize(out.frames * out.markers);
  out.seen.resize(out.frames * out.markers);
  for (std::size_t f = 0; f < out.frames; ++f) {
    for (std::size_t m = 0; m < out.markers; ++m) {
      const std::size_t i = tracks.index(f, static_cast<std::size_t>(binding.point_of_marker[m]));
      const std::array<double, 3>& p = tracks.positions[i];
      const Eigen::Vector3d lab(p[0] * 1000, p[1] * 1000, p[2] * 1000);
      out.positions_mm[f * out.markers + m] =
          up == LabUp::z ? Eigen::Vector3d(lab.x(), lab.z(), -lab.y()) : lab;
      out.seen[f * out.markers + m] = tracks.seen[i] ? 1 : 0;
    }
  }
  return out;
}

}  // namespace swh::motion
