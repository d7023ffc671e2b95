// A stored take's speech, alignment and motion, measured for its analysts.
#include "review/take_analysis.hpp"

#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/point_tracks.hpp"
#include "formats/take_stream.hpp"
#include "motion/forward_kinematics.hpp"
#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

std::string stored_path(store::Store& store, const std::string& sha256, const std::string& what) {
  std::optional<store::ObjectRecord> object = store.catalog().files().find_object(sha256);
  if (!object) {
    throw Error(Errc::not_found, "the catalog lists no stored object for " + what,
                ErrorPosition::of(store.root()), "run `swh store check`");
  }
  return store.absolute(object->path);
}

std::string stored_path(store::Store& store, const store::StreamRecord& stream) {
  return stored_path(store, stream.sha256, stream.file_name);
}

// The skeleton when there is one (what the synthesis will play), else the markers.
const store::StreamRecord* motion_stream(const std::vector<store::StreamRecord>& streams) {
  const store::StreamRecord* markers = nullptr;
  for (const store::StreamRecord& s : streams) {
    if (s.kind == StreamKind::motion) return &s;
    if (s.kind == StreamKind::markers && !markers) markers = &s;
  }
  return markers;
}

// `solved`: the skeleton solved from the markers `stream`, measured in their place.
void measure_motion(store::Store& store, const store::StreamRecord& stream,
                    const std::optional<store::SolvedMotionRecord>& solved, TakeAnalysis& out) {
  store::Catalog& catalog = store.catalog();
  std::optional<store::SyncRecord> placed = catalog.streams().sync(stream.id);
  if (std::optional<store::OverrideRecord> set = catalog.streams().latest_override(stream.id)) {
    out.motion_offset_s = set->offset_s;
    out.motion_drift = set->drift;
  } else if (placed && !placed->flagged) {
    out.motion_offset_s = placed->offset_s;
    out.motion_drift = placed->drift;
  } else {
    out.notes.push_back(stream.file_name +
                        (placed ? ": its sync is flagged; an operator must decide it first"
                                : ": not synced to the take's audio"));
    return;
  }
  const std::string path =
      solved ? stored_path(store, solved->sha256, "the skeleton solved from " + stream.file_name)
             : stored_path(store, stream);
  std::optional<formats::BvhMotion> skeleton;
  if (stream.kind == StreamKind::motion || solved) skeleton = formats::read_bvh(path);
  const PointTracks tracks =
      skeleton ? motion::joint_tracks(*skeleton) : formats::point_tracks(formats::read_c3d(path));
  try {
    out.effort = prosody::motion_effort(tracks);
    out.skeleton = std::move(skeleton);
    out.motion = stream;
    out.solved = solved;
    out.motion_path = path;
    for (const std::string& note : out.effort->notes)
      out.notes.push_back(stream.file_name + ": " + note);
  } catch (const Error& e) {
    if (e.code() != Errc::not_found) throw;
    out.notes.push_back(stream.file_name + ": " + e.message());
  }
}

}  // namespace

TakeSound read_take_sound(store::Store& store, const store::TakeRecord& take,
                          const std::vector<store::StreamRecord>& streams) {
  const store::StreamRecord* audio = store::reference_audio(store.catalog(), streams);
  if (!audio) {
    ErrorPosition where;
    where.source = take.name;
    throw Error(Errc::not_found, "take " + take.name + " has no audio stream", where,
                "ingest the take's recorder audio with `swh ingest`");
  }
  TakeSound out;
  out.audio = *audio;
  out.path = stored_path(store, *audio);
  formats::TakeStream sound = formats::read_take_stream(out.path, audio->file_name, {});
  out.speech = std::move(sound.sound);
  out.sample_rate = sound.sound_rate;
  return out;
}

TakeSound read_take_sound(store::Store& store, const store::TakeRecord& take) {
  return read_take_sound(store, take, store.catalog().streams().of_take(take.id));
}

TakeAnalysis analyse_take(store::Store& store, const store::TakeRecord& take) {
  store::Catalog& catalog = store.catalog();
  TakeAnalysis out;
  out.take = take;
  const std::vector<store::StreamRecord> streams = catalog.streams().of_take(take.id);
  TakeSound sound = read_take_sound(store, take, streams);
  out.audio = std::move(sound.audio);
  out.audio_path = std::move(sound.path);
  out.speech = std::move(sound.speech);
  out.sample_rate = sound.sample_rate;
  out.pitch = prosody::track_pitch(out.speech, out.sample_rate);
  out.intensity = prosody::track_intensity(out.speech, out.sample_rate);

  out.alignment = catalog.alignments().latest(take.id);
  if (out.alignment && out.alignment->stream_id == out.audio.id) {
    out.words = catalog.alignments().words(out.alignment->id);
    out.phones = catalog.alignments().phones(out.alignment->id);
    out.phrases = catalog.alignments().phrases(out.alignment->id);
  } else {
    out.alignment.reset();
    out.notes.push_back("not aligned: `swh align --session` first");
  }

  if (const store::StreamRecord* motion = motion_stream(streams)) {
    // A markers-only take's skeleton is the one solved from those markers (`swh solve`).
    std::optional<store::SolvedMotionRecord> solved;
    if (motion->kind == StreamKind::markers) {
      solved = catalog.solves().latest_motion(take.id);
      if (solved && solved->markers_stream_id != motion->id) solved.reset();
    }
    measure_motion(store, *motion, solved, out);
  } else {
    out.notes.push_back("no motion stream");
  }
  return out;
}

}  // namespace swh::review
