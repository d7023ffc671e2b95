// A session's markers-only takes solved into skeletons and stored as their derived stream.
#include "motion/session_solve.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "core/json_text.hpp"
#include "core/parallel.hpp"
#include "core/sha256.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/point_tracks.hpp"
#include "motion/subject_calibration.hpp"
#include "swh/error.hpp"

namespace swh::motion {
namespace {

namespace fs = std::filesystem;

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

// The prefix of the points a set's markers were bound to ("Nick01" of "Nick01:LFHD").
std::string subject_of(const MarkerSet& set, const PointTracks& tracks, const std::string& asked) {
  const MarkerBinding binding = bind_markers(set, tracks, asked);
  for (int point : binding.point_of_marker) {
    if (point < 0) continue;
    const std::string& label = tracks.labels[static_cast<std::size_t>(point)];
    const std::size_t colon = label.find(':');
    return colon == std::string::npos ? std::string() : label.substr(0, colon);
  }
  return asked;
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
    t.subject = subject_of(set, tracks, options.subject);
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

// The BVH text stored as an object of the store, by way of a file beside nothing else.
store::StoredObject put_text(store::Store& store, const std::string& text,
                             const std::string& name) {
  const fs::path scratch =
      fs::temp_directory_path() / ("swh-solve-" + std::to_string(::getpid()) + "-" + name + ".bvh");
  write_file(scratch.string(), text);
  try {
    const store::StoredObject object = store.put(scratch.string());
    fs::remove(scratch);
    return object;
  } catch (...) {
    std::error_code ignored;
    fs::remove(scratch, ignored);
    throw;
  }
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
  const std::optional<store::SessionRecord> session = catalog.sessions().find(session_name);
  if (!session) {
    throw Error(Errc::not_found, "no session " + session_name, ErrorPosition::of(store.root()),
                "`swh session list` lists the store's sessions");
  }
  const MarkerSet set =
      options.marker_set.empty() ? plug_in_gait_full_body() : read_marker_set(options.marker_set);
  const formats::BvhMotion skeleton = formats::read_bvh(options.skeleton);
  check_segments(set, skeleton);
  const std::string set_digest = marker_set_digest(set);
  const std::string skeleton_digest = store::Store::hash_file(options.skeleton);

  // Every markers-only take: a take with a delivered skeleton plays that one.
  std::vector<MarkersTake> takes;
  for (const store::TakeRecord& take : catalog.takes().latest_versions(session->id)) {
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
  std::vector<std::size_t> to_solve;
  std::set<std::string> subjects_needed;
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
        to_solve.push_back(out.takes.size());
        subjects_needed.insert(t.subject);
      }
    }
    out.takes.push_back(std::move(result));
  }
  std::vector<std::size_t> take_of_result;  // out.takes index -> takes index
  for (std::size_t i = 0; i < takes.size(); ++i)
    if (!options.take || takes[i].take.name == *options.take) take_of_result.push_back(i);

  const std::vector<std::string> subjects(subjects_needed.begin(), subjects_needed.end());
  std::vector<Calibration> calibrations(subjects.size());
  parallel_for(subjects.size(), options.threads, [&](std::size_t k) {
    const MarkersTake& t = takes[calibration_take.at(subjects[k])];
    say("calibrating " + (subjects[k].empty() ? std::string("the performer") : subjects[k]) +
        " on " + t.take.name);
    calibrations[k] = calibrate_subject(skeleton, set, *t.frames);
  });
  auto calibration_of = [&](const std::string& subject) -> const Calibration& {
    return calibrations[static_cast<std::size_t>(
        std::find(subjects.begin(), subjects.end(), subject) - subjects.begin())];
  };

  std::vector<SolvedTake> solved(to_solve.size());
  std::atomic<std::size_t> done{0};
  parallel_for(to_solve.size(), options.threads, [&](std::size_t k) {
    const MarkersTake& t = takes[take_of_result[to_solve[k]]];
    const Calibration& c = calibration_of(t.subject);
    solved[k] = solve_take(c.subject, skeleton, *t.frames, {}, c.poses);
    say("solved " + t.take.name + ": markers " + std::to_string(solved[k].rms_mm).substr(0, 5) +
        " mm RMS (" + std::to_string(++done) + " of " + std::to_string(to_solve.size()) + ")");
  });

  // Stored in the session's order, whatever order the threads finished in.
  std::vector<store::StoredObject> objects;
  for (std::size_t k = 0; k < to_solve.size(); ++k)
    objects.push_back(put_text(store, formats::write_bvh(solved[k].bvh),
                               std::to_string(takes[take_of_result[to_solve[k]]].take.id)));
  sqlite::Transaction change(catalog.database());
  std::map<std::string, std::int64_t> calibration_ids;
  for (std::size_t k = 0; k < subjects.size(); ++k) {
    const std::size_t i = calibration_take.at(subjects[k]);
    const Calibration& c = calibrations[k];
    store::CalibrationRecord record;
    record.session_id = session->id;
    record.subject = subjects[k];
    record.marker_set = set.name;
    record.take_id = takes[i].take.id;
    record.inputs = calibration_inputs(i);
    record.solver = kSolverVersion;
    record.mm_per_unit = c.subject.mm_per_unit;
    record.rms_mm = c.rms_mm;
    record.frames_used = c.frames_used;
    record.details = json_text(calibration_details(c));
    calibration_ids[subjects[k]] = catalog.solves().add_calibration(record);
    out.calibrations.push_back(
        {subjects[k], takes[i].take.name, c.frames_used, c.rms_mm, c.subject.mm_per_unit});
  }
  for (std::size_t k = 0; k < to_solve.size(); ++k) {
    const std::size_t i = take_of_result[to_solve[k]];
    const SolvedTake& s = solved[k];
    catalog.files().add_object({objects[k].sha256, objects[k].size, objects[k].path});
    double lowest = 1;
    for (const FrameFit& f : s.frames) lowest = std::min(lowest, f.confidence);
    nlohmann::json moved = nlohmann::json::array();
    for (const MovedMarker& m : s.moved)
      moved.push_back({{"label", m.label}, {"rms_mm", m.rms_mm}, {"moved_mm", m.moved_mm}});
    store::SolvedMotionRecord record;
    record.take_id = takes[i].take.id;
    record.markers_stream_id = takes[i].markers.id;
    record.calibration_id = calibration_ids.at(takes[i].subject);
    record.sha256 = objects[k].sha256;
    record.inputs = take_inputs(takes[i]);
    record.solver = kSolverVersion;
    record.mm_per_unit = s.mm_per_unit;
    record.rms_mm = s.rms_mm;
    record.frames = static_cast<std::int64_t>(s.frames.size());
    record.lowest_confidence = lowest;
    record.details = json_text({{"moved", moved}});
    catalog.solves().add_motion(record);
    TakeSolve& result = out.takes[to_solve[k]];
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
