// A unit database read for unit selection.
#include "synth/unit_library.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "author/condition.hpp"
#include "author/network.hpp"
#include "formats/bvh.hpp"
#include "motion/forward_kinematics.hpp"
#include "swh/error.hpp"

namespace swh::synth {
namespace {

// Motions on different skeletons cannot be blended; a distance no real pair reaches keeps
// them apart without making costs infinite.
constexpr double kUnblendable_m2 = 1000;

}  // namespace

double standing_metres_per_unit(const formats::BvhMotion& m) {
  const motion::BvhPose pose = motion::forward_kinematics(m, 0);
  double low = 0, high = 0;
  for (const Eigen::Vector3d& p : pose.positions) {
    low = std::min(low, p.y());
    high = std::max(high, p.y());
  }
  return high > low ? 1.75 / (high - low) : 1.0;
}

namespace {

// Poses at `samples` times evenly over [from, from + span], floor-relative, in metres.
std::vector<Eigen::Vector3f> poses_over(const formats::BvhMotion& m, double from_s, double span_s,
                                        int samples, double metres_per_unit) {
  std::vector<Eigen::Vector3f> out;
  for (int k = 0; k < samples; ++k) {
    const double t = from_s + span_s * k / std::max(1, samples - 1);
    const double frame =
        std::clamp(std::round(t * m.frame_rate()), 0.0, static_cast<double>(m.frame_count - 1));
    for (const Eigen::Vector3d& p : floor_relative_pose(m, static_cast<std::size_t>(frame)))
      out.push_back((p * metres_per_unit).cast<float>());
  }
  return out;
}

std::pair<double, double> peak_span(const std::vector<unitdb::UnitMark>& marks, const char* kind,
                                    double phrase_start_s, double phrase_end_s) {
  double first = -1, last = -1;
  for (const unitdb::UnitMark& m : marks) {
    if (m.kind != kind) continue;
    if (first < 0) first = m.time_s;
    last = m.time_s;
  }
  if (first < 0) first = last = 0.5 * (phrase_start_s + phrase_end_s);
  return {first, last};
}

// The phrasal network as the unit database stores it, compiled when the database was built: the
// game parses its conditions (small expressions) but never the grammar.
author::Network stored_network(const unitdb::UnitNetwork& stored, const std::string& path) {
  author::Network network;
  network.source = stored.grammar_name;
  network.state_count = stored.state_count;
  network.start = stored.start;
  network.final = stored.final;
  for (std::size_t c = 0; c < stored.conditions.size(); ++c) {
    const unitdb::UnitCondition& condition = stored.conditions[c];
    ErrorPosition where = ErrorPosition::of(path);
    where.line = condition.line;
    try {
      network.conditions.push_back(
          {author::Condition::parse(condition.text, where), condition.text, condition.line});
    } catch (const Error& e) {
      throw Error(Errc::format_error,
                  "the unit database's condition " + std::to_string(c) + " (\"" + condition.text +
                      "\") does not parse: " + e.message(),
                  ErrorPosition::of(path),
                  "build the database again with this swh (`swh db build`)");
    }
  }
  for (const unitdb::UnitEdge& e : stored.edges) {
    author::Edge edge;
    edge.id = e.id;
    edge.from = e.from;
    edge.to = e.to;
    for (std::size_t at = 0; at < e.text.size();) {
      const std::size_t end = std::min(e.text.find(' ', at), e.text.size());
      if (end > at) edge.words.push_back(e.text.substr(at, end - at));
      at = end + 1;
    }
    edge.conditions = e.conditions;
    edge.functions = e.functions;
    edge.content_key = e.content_key;
    network.edges.push_back(std::move(edge));
  }
  author::index_states(network);
  return network;
}

bool successive(const unitdb::UnitOrigin& a, const unitdb::UnitOrigin& b) {
  return a.session == b.session && a.take == b.take && b.phrase == a.phrase + 1;
}

}  // namespace

formats::BvhMotion skeleton_motion(const unitdb::UnitSkeleton& skeleton,
                                   const std::string& source) {
  formats::BvhMotion m;
  m.source = source;
  for (const unitdb::UnitJoint& j : skeleton.joints) {
    formats::BvhJoint joint;
    joint.name = j.name;
    joint.parent = j.parent;
    joint.offset = Eigen::Vector3d(j.offset[0], j.offset[1], j.offset[2]);
    joint.end_site = j.end_site;
    std::size_t start = 0;
    while (start < j.channels.size()) {
      const std::size_t end = std::min(j.channels.find(' ', start), j.channels.size());
      const std::optional<formats::BvhChannel> c =
          formats::bvh_channel_of(std::string_view(j.channels).substr(start, end - start));
      if (!c) {
        throw Error(Errc::format_error, "joint " + j.name + " has a channel BVH does not know",
                    ErrorPosition::of(source), "build the unit database again");
      }
      joint.channels.push_back(*c);
      start = end + 1;
    }
    joint.first_channel = m.channel_count;
    m.channel_count += joint.channels.size();
    m.joints.push_back(std::move(joint));
  }
  if (m.channel_count != skeleton.channel_count) {
    throw Error(Errc::format_error, "a skeleton's joints do not add up to its channel count",
                ErrorPosition::of(source), "build the unit database again");
  }
  return m;
}

formats::BvhMotion unit_motion(unitdb::UnitDatabase& file, const unitdb::MotionUnit& unit) {
  formats::BvhMotion m = skeleton_motion(file.skeleton(unit.skeleton_id), file.path());
  m.frame_time_s = 1.0 / unit.frame_rate;
  m.frame_count = static_cast<std::size_t>(unit.frame_count);
  const std::vector<float> frames = file.motion_frames(unit.id);
  m.values.assign(frames.begin(), frames.end());
  return m;
}

std::vector<Eigen::Vector3d> floor_relative_pose(const formats::BvhMotion& m, std::size_t frame) {
  motion::BvhPose pose = motion::forward_kinematics(m, frame);
  const Eigen::Vector3d floor(pose.positions[0].x(), 0, pose.positions[0].z());
  for (Eigen::Vector3d& p : pose.positions) p -= floor;
  return pose.positions;
}

UnitLibrary UnitLibrary::load(unitdb::UnitDatabase& database, const LibraryOptions& options) {
  UnitLibrary library;
  library.options_ = options;
  library.generator_ =
      std::make_unique<author::Generator>(stored_network(database.network(), database.path()));

  std::map<std::string, std::vector<std::size_t>> sounds_by_words;
  for (const unitdb::SoundUnit& u : database.sound_units()) {
    SoundFeatures f;
    f.id = u.id;
    f.origin = u.origin;
    f.phrase_start_s = u.phrase_start_s;
    f.phrase_end_s = u.phrase_end_s;
    std::tie(f.first_peak_s, f.last_peak_s) =
        peak_span(u.peaks, "pitch_peak", u.phrase_start_s, u.phrase_end_s);
    f.first_peak_f0_hz = u.peaks.empty() ? u.f0_start_hz : u.peaks.front().value;
    f.next_peak_f0_hz = u.next_peak_f0_hz.value_or(0);
    f.f0_start_hz = u.f0_start_hz;
    f.f0_end_hz = u.f0_end_hz;
    sounds_by_words[u.word_key].push_back(library.sounds_.size());
    library.sounds_.push_back(std::move(f));
  }

  std::map<std::string, std::vector<std::size_t>> motions_by_edge, expressive, descriptive;
  for (const unitdb::MotionUnit& u : database.motion_units()) {
    if (u.frame_count == 0) continue;  // nothing to play
    const formats::BvhMotion m = unit_motion(database, u);
    const double scale =
        options.metres_per_unit > 0 ? options.metres_per_unit : standing_metres_per_unit(m);
    MotionFeatures f;
    f.id = u.id;
    f.origin = u.origin;
    f.gesture_class = u.gesture_class;
    f.phrase_start_s = u.phrase_start_s;
    f.phrase_end_s = u.phrase_end_s;
    std::tie(f.first_peak_s, f.last_peak_s) =
        peak_span(u.marks, "effort_peak", u.phrase_start_s, u.phrase_end_s);
    f.clip_s = u.duration_s();
    f.after_end = poses_over(m, u.phrase_end_s, options.overlay_s, options.overlay_samples, scale);
    f.before_start = poses_over(m, u.phrase_start_s - options.overlay_s, options.overlay_s,
                                options.overlay_samples, scale);
    const std::size_t index = library.motions_.size();
    motions_by_edge[u.origin.edge_id].push_back(index);
    if (u.gesture_class == GestureClass::expressive)
      for (const std::string& function : u.functions) expressive[function].push_back(index);
    if (u.gesture_class == GestureClass::descriptive) descriptive[u.content_key].push_back(index);
    library.motions_.push_back(std::move(f));
  }

  for (const author::Edge& edge : library.network().edges) {
    EdgeCandidates& c = library.candidates_.emplace_back();
    if (edge.empty()) continue;
    c.sounds = sounds_by_words[unitdb::unit_word_key(edge.text())];
    std::set<std::size_t> motions(motions_by_edge[edge.id].begin(), motions_by_edge[edge.id].end());
    for (const std::string& function : edge.functions)
      motions.insert(expressive[function].begin(), expressive[function].end());
    motions.insert(descriptive[edge.content_key].begin(), descriptive[edge.content_key].end());
    c.motions.assign(motions.begin(), motions.end());
  }
  return library;
}

bool UnitLibrary::contiguous_sounds(std::size_t a, std::size_t b) const {
  return successive(sounds_[a].origin, sounds_[b].origin);
}

bool UnitLibrary::contiguous_motions(std::size_t a, std::size_t b) const {
  return successive(motions_[a].origin, motions_[b].origin);
}

double UnitLibrary::joint_distance(std::size_t a, std::size_t b) const {
  const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
  {
    std::lock_guard<std::mutex> hold(*cache_lock_);
    if (auto found = joint_cache_.find(key); found != joint_cache_.end()) return found->second;
  }
  const std::vector<Eigen::Vector3f>& from = motions_[a].after_end;
  const std::vector<Eigen::Vector3f>& to = motions_[b].before_start;
  double distance = kUnblendable_m2;
  if (from.size() == to.size() && !from.empty()) {
    double sum = 0;
    for (std::size_t i = 0; i < from.size(); ++i) sum += (from[i] - to[i]).squaredNorm();
    distance = sum / static_cast<double>(from.size());
  }
  std::lock_guard<std::mutex> hold(*cache_lock_);
  joint_cache_.emplace(key, distance);
  return distance;
}

}  // namespace swh::synth
