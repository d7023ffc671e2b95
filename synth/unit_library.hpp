// What unit selection needs of a unit database, read once when a game opens it: the run-time
// generator of its grammar; per unit the landmarks and pitches of the costs; per motion unit the
// joints' positions across the overlay windows where it would be blended; per edge its
// candidates (paper, section 3.3.1: sounds of the same words; motions of the edge, expressive
// motions of edges sharing a function, descriptive motions only of the same content). Pair
// costs that depend only on the database are computed on first use and kept.
//
//   unitdb::UnitDatabase file = unitdb::UnitDatabase::open("units.sqlite");
//   UnitLibrary library = UnitLibrary::load(file);
//   const EdgeCandidates& c = library.candidates(edge_index);
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "author/generator.hpp"
#include "formats/bvh.hpp"
#include "unitdb/unit_database.hpp"

namespace swh::synth {

struct LibraryOptions {
  double overlay_s = 0.2;      // the overlay window of a blend (Witkin & Popović)
  int overlay_samples = 5;     // poses the joint cost averages over the window
  double metres_per_unit = 0;  // of the skeleton's offsets; 0: guessed from its height
};

// Times in seconds on the unit's clip; "peaks" are the first and last pitch peaks of a sound and
// the first and last effort peaks of a motion, the ends of its playback window.
struct SoundFeatures {
  std::int64_t id = 0;
  unitdb::UnitOrigin origin;
  double phrase_start_s = 0, phrase_end_s = 0, first_peak_s = 0, last_peak_s = 0;
  double first_peak_f0_hz = 0;
  double next_peak_f0_hz = 0;  // 0: the phrase ended its take
  double f0_start_hz = 0, f0_end_hz = 0;
};

struct MotionFeatures {
  std::int64_t id = 0;
  unitdb::UnitOrigin origin;
  std::optional<GestureClass> gesture_class;
  double phrase_start_s = 0, phrase_end_s = 0, first_peak_s = 0, last_peak_s = 0;
  double clip_s = 0;
  // Joint positions (metres, relative to the root's place on the floor) at `overlay_samples`
  // times across the overlay window after the phrase's end and before its start, joint after
  // joint: what the joint cost compares.
  std::vector<Eigen::Vector3f> after_end, before_start;
};

struct EdgeCandidates {
  std::vector<std::size_t> sounds, motions;  // indices into sounds() and motions()
};

// A stored skeleton as BVH, without frames. Throws swh::Error (format_error) for channels BVH
// does not know, naming `source`.
formats::BvhMotion skeleton_motion(const unitdb::UnitSkeleton& skeleton, const std::string& source);

// The scale (metres per skeleton unit) that makes a skeleton's first pose 1.75 m tall: a
// performer standing.
double standing_metres_per_unit(const formats::BvhMotion& motion);

// A motion unit as BVH: its skeleton and its frames. Throws as the database's reads do.
formats::BvhMotion unit_motion(unitdb::UnitDatabase& file, const unitdb::MotionUnit& unit);

// World joint positions of a frame, relative to the root's place on the floor (BVH is y-up):
// what is compared when poses of different clips are.
std::vector<Eigen::Vector3d> floor_relative_pose(const formats::BvhMotion& motion,
                                                 std::size_t frame);

class UnitLibrary {
 public:
  // Throws swh::Error: format_error when a stored condition of the network does not parse,
  // and as the database's reads do.
  static UnitLibrary load(unitdb::UnitDatabase& database, const LibraryOptions& options = {});

  const LibraryOptions& options() const { return options_; }
  const author::Generator& generator() const { return *generator_; }
  const author::Network& network() const { return generator_->network(); }
  const std::vector<SoundFeatures>& sounds() const { return sounds_; }
  const std::vector<MotionFeatures>& motions() const { return motions_; }
  // Of a network edge by index; empty for an empty edge.
  const EdgeCandidates& candidates(int edge) const {
    return candidates_[static_cast<std::size_t>(edge)];
  }
  bool contiguous_sounds(std::size_t a, std::size_t b) const;
  bool contiguous_motions(std::size_t a, std::size_t b) const;
  // The mean squared distance (m²) between motion a's poses after its phrase and motion b's
  // before its phrase; kept once computed. Safe to call from several threads.
  double joint_distance(std::size_t a, std::size_t b) const;

 private:
  UnitLibrary() = default;
  LibraryOptions options_;
  std::unique_ptr<author::Generator> generator_;
  std::vector<SoundFeatures> sounds_;
  std::vector<MotionFeatures> motions_;
  std::vector<EdgeCandidates> candidates_;
  mutable std::unique_ptr<std::mutex> cache_lock_ = std::make_unique<std::mutex>();
  mutable std::unordered_map<std::uint64_t, double> joint_cache_;
};

}  // namespace swh::synth
