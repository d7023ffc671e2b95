// A session's markers-only takes solved into skeletons and stored as their derived stream.
#include "motion/session_solve.hpp"

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>

#include <nlohmann/json.hpp>

#include "core/json_text.hpp"
#include "core/parallel.hpp"
#include "core/sha256.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/point_tracks.hpp"
#include "motion/subject_calibration.hpp"
#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::motion {
namespace {

// A markers-only take as read for solving.
struct MarkersTake {
  store::TakeRecord take;
  store::StreamRecord markers;
  std::string path;  // the markers' stored object; empty when the catalog lists none
  std::string subject;
  std::optional<MarkerFrames> frames;
  std::string note;  // why it cannot be solved
};

// What identifies a marker set's content, whatever file it came from.
std::string marker_set_digest(const MarkerSet& set) {
  std::string text;
  char line[256];
  for (const MarkerPlacement& m : set.markers) {
    std::snprintf(line, sizeof line, "%s %s %.17g", m.label.c_str(), m.segment.c_str(), m.weight);
    text += line;
    if (m.nominal_mm) {
      std::snprintf(line, sizeof line, " %.17g %.17g %.17g", m.nominal_mm->x(), m.nominal_mm->y(),
                    m.nominal_mm->z());
      text += line;
    }
    text += '\n';
  }
  for (const StiffJoint& s : set.stiff_joints) {
    std::snprintf(line, sizeof line, "stiffen %s %.17g\n", s.joint.c_str(), s.stiffness);
    text += line;
  }
  return sha256_hex(text);
}

// On a worker thread: only the file, never the catalog.
void read_markers(const MarkerSet& set, const SessionSolveOptions& options, MarkersTake& t) {
  if (t.path.empty()) {
    t.note = "the catalog lists no stored object for " + t.markers.file_name +
             " (run `swh store check`)";
    return;
  }
  try {
    const PointTracks tracks = formats::point_tracks(formats::read_c3d(t.path));
    t.frames = marker_frames(tracks, set, options.up, options.subject);
    t.subject = t.frames->subject;
  } catch (const Error& e) {
    t.note = t.markers.file_name + ": " + e.message() +
             (e.hint().empty() ? std::string() : " (" + e.hint() + ")");
  }
}

nlohmann::json calibration_details(const Calibration& c) {
  nlohmann::json segments = nlohmann::json::array(), markers = nlohmann::json::array();
  for (const SegmentLength& s : c.segments)
    segments.push_back({{"from", s.from}, {"to", s.to}, {"length_mm", s.length_mm}});
  for (std::size_t m = 0; m < c.subject.labels.size(); ++m)
    markers.push_back({{"label", c.subject.labels[m]}, {"rms_mm", c.marker_rms_mm[m]}});
  return {{"segments", segments}, {"markers", markers}};
}

}  // namespace

SessionSolve solve_session(store::Store& store, const std::string& session_name,
                           const SessionSolveOptions& options,
                           const std::function<void(const std::string&)>& progress) {
  std::mutex saying;  // the workers report too
  auto say = [&](const std::string& line) {
    const std::lock_guard<std::mutex> hold(saying);
    if (progress) progress(line);
  };
  store::Catalog& catalog = store.catalog();
  const store::SessionRecord session = store::require_session(store, session_name);
  const MarkerSet set =
      options.marker_set.empty() ? plug_in_gait_full_body() : read_marker_set(options.marker_set);
  const formats::BvhMotion skeleton = formats::read_bvh(options.skeleton);
  check_segments(set, skeleton);
  const std::string set_digest = marker_set_digest(set);
  const std::string skeleton_digest = store::Store::hash_file(options.skeleton);

  // Every markers-only take: a take with a delivered skeleton plays that one.
  std::vector<MarkersTake> takes;
  for (const store::TakeRecord& take : catalog.takes().latest_versions(session.id)) {
    const std::vector<store::StreamRecord> streams = catalog.streams().of_take(take.id);
    const store::StreamRecord* markers = nullptr;
    bool skeleton_delivered = false;
    for (const store::StreamRecord& s : streams) {
      if (s.kind == StreamKind::motion) skeleton_delivered = true;
      if (s.kind == StreamKind::markers && !markers) markers = &s;
    }
    if (!markers || skeleton_delivered) continue;
    const std::optional<store::ObjectRecord> object = catalog.files().find_object(markers->sha256);
    takes.push_back(
        {take, *markers, object ? store.absolute(object->path) : "", "", std::nullopt, ""});
  }
  if (options.take && std::none_of(takes.begin(), takes.end(), [&](const MarkersTake& t) {
        return t.take.name == *options.take;
      })) {
    ErrorPosition where;
    where.source = *options.take;
    throw Error(Errc::not_found,
                "session " + session_name + " has no take " + *options.take +
                    " with markers and no skeleton",
                where, "`swh session status " + session_name + "` lists its takes and streams");
  }
  say("reading the markers of " + std::to_string(takes.size()) + " takes");
  parallel_for(takes.size(), options.threads,
               [&](std::size_t i) { read_markers(set, options, takes[i]); });

  // Each performer's calibration take: the one asked for, else their first.
  std::map<std::string, std::size_t> calibration_take;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    if (!takes[i].frames) continue;
    if (options.calibrate_on ? takes[i].take.name == *options.calibrate_on
                             : !calibration_take.count(takes[i].subject))
      calibration_take[takes[i].subject] = i;
  }
  if (options.calibrate_on && calibration_take.empty()) {
    ErrorPosition where;
    where.source = *options.calibrate_on;
    throw Error(Errc::not_found,
                "session " + session_name + " has no take " + *options.calibrate_on +
                    " whose markers can be calibrated on",
                where, "name a take of the performer with markers (`swh session status`)");
  }
  auto calibration_inputs = [&](std::size_t i) {
    return sha256_hex(json_text({{"markers", takes[i].markers.sha256},
                                 {"marker_set", set_digest},
                                 {"skeleton", skeleton_digest},
                                 {"subject", takes[i].subject}}));
  };
  // What a take's solve is made from: the same again is the same solve.
  auto take_inputs = [&](const MarkersTake& t) {
    return sha256_hex(
        json_text({{"markers", t.markers.sha256},
                   {"calibration", calibration_inputs(calibration_take.at(t.subject))}}));
  };

  SessionSolve out;
  struct ToSolve {
    std::size_t result;  // in out.takes
    const MarkersTake* take;
  };
  std::vector<ToSolve> to_solve;
  std::map<std::string, Calibration> calibrations;  // of the performers with a take to solve
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const MarkersTake& t = takes[i];
    if (options.take && t.take.name != *options.take) continue;
    TakeSolve result;
    result.take = t.take.name;
    result.subject = t.subject;
    if (!t.frames) {
      result.note = t.note;
    } else if (!calibration_take.count(t.subject)) {
      result.note = "no take of subject " + t.subject + " to calibrate on (--calibrate-on names " +
                    "another performer's take)";
    } else {
      const std::string inputs = take_inputs(t);
      const std::optional<store::SolvedMotionRecord> before =
          catalog.solves().latest_motion(t.take.id);
      if (before && !options.force && before->solver == kSolverVersion &&
          before->inputs == inputs && before->markers_stream_id == t.markers.id) {
        result.skipped = true;
        result.solved = true;
        result.frames = static_cast<std::size_t>(before->frames);
        result.rms_mm = before->rms_mm;
        result.lowest_confidence = before->lowest_confidence;
        result.sha256 = before->sha256;
      } else {
        to_solve.push_back({out.takes.size(), &t});
        calibrations[t.subject];
      }
    }
    out.takes.push_back(std::move(result));
  }
  std::vector<std::pair<const std::string, Calibration>*> to_calibrate;
  for (auto& performer : calibrations) to_calibrate.push_back(&performer);
  parallel_for(to_calibrate.size(), options.threads, [&](std::size_t k) {
    auto& [subject, calibration] = *to_calibrate[k];
    const MarkersTake& t = takes[calibration_take.at(subject)];
    say("calibrating " + (subject.empty() ? std::string("the performer") : subject) + " on " +
        t.take.name);
    calibration = calibrate_subject(skeleton, set, *t.frames);
  });

  std::vector<SolvedTake> solved(to_solve.size());
  std::atomic<std::size_t> done{0};
  parallel_for(to_solve.size(), options.threads, [&](std::size_t k) {
    const MarkersTake& t = *to_solve[k].take;
    const Calibration& c = calibrations.at(t.subject);
    solved[k] = solve_take(c.subject, skeleton, *t.frames, {}, c.poses);
    say("solved " + t.take.name + ": markers " + std::to_string(solved[k].rms_mm).substr(0, 5) +
        " mm RMS (" + std::to_string(++done) + " of " + std::to_string(to_solve.size()) + ")");
  });

  // Stored in the session's order, whatever order the threads finished in.
  std::vector<store::StoredObject> objects;
  for (const SolvedTake& s : solved) objects.push_back(store.put_bytes(formats::write_bvh(s.bvh)));
  sqlite::Transaction change(catalog.database());
  std::map<std::string, std::int64_t> calibration_ids;
  for (const auto& [subject, c] : calibrations) {
    const std::size_t i = calibration_take.at(subject);
    store::CalibrationRecord record;
    record.session_id = session.id;
    record.subject = subject;
    record.marker_set = set.name;
    record.take_id = takes[i].take.id;
    record.inputs = calibration_inputs(i);
    record.solver = kSolverVersion;
    record.mm_per_unit = c.subject.mm_per_unit;
    record.rms_mm = c.rms_mm;
    record.frames_used = c.frames_used;
    record.details = json_text(calibration_details(c));
    calibration_ids[subject] = catalog.solves().add_calibration(record);
    out.calibrations.push_back(
        {subject, takes[i].take.name, c.frames_used, c.rms_mm, c.subject.mm_per_unit});
  }
  for (std::size_t k = 0; k < to_solve.size(); ++k) {
    const MarkersTake& t = *to_solve[k].take;
    const SolvedTake& s = solved[k];
    catalog.files().add_object({objects[k].sha256, objects[k].size, objects[k].path});
    double lowest = 1;
    for (const FrameFit& f : s.frames) lowest = std::min(lowest, f.confidence);
    nlohmann::json moved = nlohmann::json::array();
    for (const MovedMarker& m : s.moved)
      moved.push_back({{"label", m.label}, {"rms_mm", m.rms_mm}, {"moved_mm", m.moved_mm}});
    store::SolvedMotionRecord record;
    record.take_id = t.take.id;
    record.markers_stream_id = t.markers.id;
    record.calibration_id = calibration_ids.at(t.subject);
    record.sha256 = objects[k].sha256;
    record.inputs = take_inputs(t);
    record.solver = kSolverVersion;
    record.mm_per_unit = s.mm_per_unit;
    record.rms_mm = s.rms_mm;
    record.frames = static_cast<std::int64_t>(s.frames.size());
    record.lowest_confidence = lowest;
    record.details = json_text({{"moved", moved}});
    catalog.solves().add_motion(record);
    TakeSolve& result = out.takes[to_solve[k].result];
    result.solved = true;
    result.frames = s.frames.size();
    result.rms_mm = s.rms_mm;
    result.lowest_confidence = lowest;
    result.moved = s.moved;
    result.sha256 = objects[k].sha256;
  }
  change.commit();
  return out;
}

}  // namespace swh::motion
