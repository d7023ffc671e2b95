// A take's files into the store and the catalog, all or nothing.
#include "ingest/take_ingest.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "core/crash_point.hpp"
#include "core/file.hpp"
#include "core/json_text.hpp"
#include "core/timecode.hpp"
#include "ingest/camera_timing.hpp"
#include "ingest/captured_take.hpp"
#include "store/session.hpp"
#include "swh/error.hpp"

namespace swh::ingest {
namespace fs = std::filesystem;
namespace {

std::string take_label(int line, int take) {
  char name[32];
  std::snprintf(name, sizeof name, "L%03d_T%02d", line, take);
  return name;
}

struct Expanded {
  std::vector<std::string> files;     // absolute paths
  std::vector<std::string> sidecars;  // the per-frame files of recorded cameras
  std::vector<std::string> ignored;
  std::string source;     // the folder, or the files' folder
  std::string name_hint;  // the folder's name, for the line and take
};

Expanded expand(const std::vector<std::string>& paths) {
  Expanded out;
  for (const std::string& given : paths) {
    std::error_code ec;
    fs::path path = fs::absolute(given).lexically_normal();
    if (!fs::exists(path, ec)) {
      ErrorPosition where;
      where.source = given;
      throw Error(Errc::not_found, "no such file or folder", where, "check the path");
    }
    if (fs::is_directory(path, ec)) {
      out.source = path.string();
      out.name_hint = path.filename().string();
      std::vector<fs::path> entries;
      for (const auto& entry : fs::directory_iterator(path)) entries.push_back(entry.path());
      std::sort(entries.begin(), entries.end());
      for (const fs::path& entry : entries) {
        std::string name = entry.filename().string();
        if (name.starts_with(".")) continue;  // hidden: a recorder's or the OS's own
        if (!fs::is_regular_file(entry, ec)) {
          out.ignored.push_back(name + ": not a regular file");
        } else if (is_sidecar_name(name)) {
          out.sidecars.push_back(entry.string());
        } else if (formats::has_media_extension(name) ||
                   formats::recognise_stream(entry.string())) {
          out.files.push_back(entry.string());
        } else {
          out.ignored.push_back(name + ": not capture media");
        }
      }
    } else if (is_sidecar_name(path.filename().string())) {
      out.sidecars.push_back(path.string());
    } else {
      out.files.push_back(path.string());
      if (out.source.empty()) out.source = path.parent_path().string();
    }
  }
  if (out.files.empty()) {
    ErrorPosition where;
    where.source = out.source;
    throw Error(Errc::not_found, "no capture media to ingest", where,
                "a take folder holds the take's WAV, video, C3D and BVH files");
  }
  return out;
}

std::string request_json(const IngestRequest& request, const std::vector<std::string>& files) {
  nlohmann::json j = {{"paths", files},
                      {"operator", request.operator_name},
                      {"tolerance_frames", request.tolerance_frames}};
  if (request.line) j["line"] = *request.line;
  if (request.take) j["take"] = *request.take;
  return json_text(j);
}

std::int64_t mtime_ns(const struct stat& st) {
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
}

SyncSettings settings_of(const store::SessionRecord& session, double tolerance_frames) {
  SyncSettings settings;
  settings.session_rate = FrameRate::parse(session.timecode_rate);
  settings.tolerance_frames = tolerance_frames;
  return settings;
}

formats::TakeStreamContext context_of(const store::SessionRecord& session) {
  formats::TakeStreamContext context;
  context.session_rate = FrameRate::parse(session.timecode_rate);
  if (!session.mocap_origin.empty())
    context.mocap_origin = Timecode::parse(session.mocap_origin, context.session_rate);
  return context;
}

store::SyncRecord sync_record(std::int64_t stream_id, const StreamPlacement& p) {
  return {stream_id,       p.offset_s, p.drift,   p.confidence,
          p.time_of_day_s, p.method,   p.flagged, p.note};
}

// Removes the objects this ingest copied in when it fails, so that the store is as it was —
// unless another ingest has registered the same content meanwhile.
class NewObjects {
 public:
  explicit NewObjects(store::Store& store) : store_(store) {}
  NewObjects(const NewObjects&) = delete;
  NewObjects& operator=(const NewObjects&) = delete;
  ~NewObjects() {
    if (kept_) return;
    for (const store::StoredObject& object : objects_) {
      try {
        if (store_.catalog().files().find_object(object.sha256)) continue;
      } catch (const Error&) {
        continue;  // cannot tell: keeping an object is safe, losing one is not
      }
      std::error_code ec;
      fs::remove(store_.absolute(object.path), ec);
    }
  }
  void add(const store::StoredObject& object) {
    if (!object.already_stored) objects_.push_back(object);
  }
  void keep() { kept_ = true; }

 private:
  store::Store& store_;
  std::vector<store::StoredObject> objects_;
  bool kept_ = false;
};

// What a take becomes with the incoming files: the latest version's streams, with the files
// added or put in place of the ones stored under the same names.
struct TakePlan {
  std::optional<store::TakeRecord> latest;
  std::vector<store::StreamRecord> kept;  // the latest version's streams that stay
  std::vector<std::size_t> fresh;         // indexes of the incoming files new to the take
  TakeChange change = TakeChange::added;
  std::vector<std::string> warnings;
};

TakePlan plan_take(store::Catalog& catalog, std::int64_t session_id, int line, int take,
                   const std::vector<formats::TakeStream>& incoming,
                   const std::vector<store::StoredObject>& objects) {
  TakePlan plan;
  plan.latest = catalog.takes().latest(session_id, line, take);
  if (plan.latest) plan.kept = catalog.streams().of_take(plan.latest->id);
  bool replaces = false;
  for (std::size_t i = 0; i < incoming.size(); ++i) {
    auto same_content =
        std::find_if(plan.kept.begin(), plan.kept.end(),
                     [&](const store::StreamRecord& s) { return s.sha256 == objects[i].sha256; });
    if (same_content != plan.kept.end()) continue;
    auto same_name = std::find_if(
        plan.kept.begin(), plan.kept.end(),
        [&](const store::StreamRecord& s) { return s.file_name == incoming[i].file_name; });
    if (same_name != plan.kept.end()) {
      replaces = true;
      plan.warnings.push_back(
          incoming[i].file_name + " differs from the file ingested under that name on " +
          plan.latest->ingested_at + " (SHA-256 " + same_name->sha256.substr(0, 12) + "… then, " +
          objects[i].sha256.substr(0, 12) +
          "… now): kept as a new version of the take; the earlier one stays in the store");
    }
    plan.fresh.push_back(i);
  }
  plan.change = !plan.latest         ? TakeChange::added
                : plan.fresh.empty() ? TakeChange::unchanged
                : replaces           ? TakeChange::new_version
                                     : TakeChange::extended;
  if (std::optional<std::string> lost = capture_loss_warning(catalog, session_id, line, take))
    plan.warnings.push_back(*lost);
  if (replaces) {
    std::set<std::string> replaced;
    for (std::size_t i : plan.fresh) replaced.insert(incoming[i].file_name);
    std::erase_if(plan.kept,
                  [&](const store::StreamRecord& s) { return replaced.count(s.file_name) > 0; });
  }
  return plan;
}

bool same_version(const std::optional<store::TakeRecord>& a,
                  const std::optional<store::TakeRecord>& b) {
  return a.has_value() == b.has_value() && (!a || (a->id == b->id && a->version == b->version));
}

}  // namespace

bool already_ingested(store::Store& store, const std::string& path) {
  std::optional<store::SourceRecord> known = store.catalog().files().find_source(path);
  struct stat st {};
  if (!known || ::stat(path.c_str(), &st) != 0) return false;
  return known->size == static_cast<std::int64_t>(st.st_size) && known->mtime_ns == mtime_ns(st);
}

IngestOutcome ingest_take(store::Store& store, const IngestRequest& request,
                          const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& text) {
    if (progress) progress(text);
  };
  store::Catalog& catalog = store.catalog();
  store::SessionRecord session = store::require_session(store, request.session);
  Expanded input = expand(request.paths);

  // Which line and take: as asked, else from the folder's name, else from the files' names.
  std::optional<int> line = request.line, take = request.take;
  if (!line || !take) {
    std::optional<std::pair<int, int>> named = store::line_and_take_from_name(input.name_hint);
    for (std::size_t i = 0; !named && i < input.files.size(); ++i)
      named = store::line_and_take_from_name(fs::path(input.files[i]).stem().string());
    if (named) {
      if (!line) line = named->first;
      if (!take) take = named->second;
    }
  }
  if (!line || !take) {
    ErrorPosition where;
    where.source = input.source;
    throw Error(Errc::invalid_argument, "cannot tell which script line and take these files are",
                where, "pass --line N --take K, or name the take folder like S01_L003_T02");
  }
  if (*take <= 0)
    throw Error(Errc::invalid_argument, "take numbers start at 1", {}, "pass --take 1 or more");
  if (!catalog.sessions().line(session.id, *line)) {
    std::vector<store::ScriptLineRecord> lines = catalog.sessions().lines(session.id);
    ErrorPosition where;
    where.source = input.source;
    throw Error(
        Errc::invalid_argument,
        "line " + std::to_string(*line) + " is not in session " + session.name + "'s script", where,
        lines.empty()
            ? "the session has no script lines"
            : "its lines are " + std::to_string(lines.front().line) + " to " +
                  std::to_string(lines.back().line) + "; check --line or the folder's name");
  }

  IngestOutcome outcome;
  outcome.session = session.name;
  outcome.line = *line;
  outcome.take = *take;
  outcome.take_name = take_label(*line, *take);
  outcome.ignored = input.ignored;

  // Every file read whole before anything is stored: damaged media stops here.
  formats::TakeStreamContext context = context_of(session);
  context.accept_short = request.accept_short;
  std::vector<formats::TakeStream> incoming;
  for (const std::string& file : input.files) {
    say("reading " + fs::path(file).filename().string());
    incoming.push_back(
        formats::read_take_stream(file, fs::path(file).filename().string(), context));
  }
  // A recorded camera's frames file places its video by the camera's clock; one that cannot
  // be read costs that placement only (the video's timecode still places it), said.
  std::vector<std::optional<CameraTiming>> timings(incoming.size());
  std::vector<std::string> sidecar_of(incoming.size());
  for (std::size_t i = 0; i < incoming.size(); ++i) {
    const std::string sidecar = sidecar_path_for(input.files[i]);
    if (incoming[i].kind != StreamKind::video ||
        std::find(input.sidecars.begin(), input.sidecars.end(), sidecar) == input.sidecars.end())
      continue;
    try {
      timings[i] = camera_timing(read_file(sidecar), sidecar, context.session_rate);
      sidecar_of[i] = sidecar;
    } catch (const Error& e) {
      incoming[i].warnings.push_back(std::string("its frames file is not used: ") + e.what());
    }
  }
  for (const std::string& sidecar : input.sidecars) {
    if (std::none_of(incoming.begin(), incoming.end(), [&](const formats::TakeStream& s) {
          return sidecar_path_for(s.path) == sidecar;
        }))
      outcome.ignored.push_back(fs::path(sidecar).filename().string() + ": no video of its name");
  }

  // The journal entry first: whatever a crash leaves from here on is accounted for by it.
  store.clear_partial_copies();
  const std::string request_text = request_json(request, input.files);
  std::vector<std::int64_t> finished_journal;
  for (const store::PendingIngest& p : catalog.files().pending_ingests()) {
    if (p.session == session.name && p.request == request_text && !process_running(p.pid))
      finished_journal.push_back(p.id);
  }
  const std::int64_t journal =
      catalog.files().begin_ingest({0, session.name, request_text, "", ::getpid()});
  finished_journal.push_back(journal);
  NewObjects copied(store);
  try {
    std::vector<store::StoredObject> objects;
    std::vector<struct stat> source_stats;
    for (const std::string& file : input.files) {
      say("copying " + fs::path(file).filename().string());
      struct stat st {};
      ::stat(file.c_str(), &st);
      source_stats.push_back(st);
      objects.push_back(store.put(file));
      copied.add(objects.back());
    }
    std::vector<store::StoredObject> sidecar_objects;
    for (std::size_t i = 0; i < incoming.size(); ++i) {
      if (!timings[i]) continue;
      sidecar_objects.push_back(store.put(sidecar_of[i]));
      copied.add(sidecar_objects.back());
      apply_camera_timing(incoming[i], *timings[i], sidecar_objects.back().sha256);
    }
    crash_point("ingest.copied");

    // The take's new version is decided and synced outside the write lock, then checked again
    // under it: should another ingest of the same take have committed meanwhile, it is
    // decided again against that one.
    for (int attempt = 1;; ++attempt) {
      TakePlan plan = plan_take(catalog, session.id, *line, *take, incoming, objects);
      const std::optional<store::TakeRecord>& latest = plan.latest;
      std::vector<store::StreamRecord>& kept = plan.kept;
      const std::vector<std::size_t>& fresh = plan.fresh;
      outcome.change = plan.change;
      outcome.warnings = plan.warnings;
      std::vector<formats::TakeStream> streams;
      if (outcome.change != TakeChange::unchanged) {
        // A stored file was accepted when it was stored, short or not.
        formats::TakeStreamContext stored = context;
        stored.accept_short = true;
        for (const store::StreamRecord& s : kept) {
          std::optional<store::ObjectRecord> object = catalog.files().find_object(s.sha256);
          streams.push_back(
              formats::read_take_stream(store.absolute(object->path), s.file_name, stored));
          if (const std::string sha = sidecar_sha256_of(s.details); !sha.empty()) {
            if (const std::optional<store::ObjectRecord> frames =
                    catalog.files().find_object(sha)) {
              apply_camera_timing(streams.back(),
                                  camera_timing(read_file(store.absolute(frames->path)),
                                                frames->path, context.session_rate),
                                  sha);
            }
          }
        }
        for (std::size_t i : fresh) streams.push_back(incoming[i]);
      }
      TakeSync sync;
      if (!streams.empty()) {
        say("syncing " + std::to_string(streams.size()) + " streams");
        sync = sync_take(streams, settings_of(session, request.tolerance_frames));
      }

      sqlite::Transaction change(catalog.database());
      if (!same_version(catalog.takes().latest(session.id, *line, *take), latest)) {
        if (attempt == 3) {
          throw Error(Errc::conflict,
                      "take " + outcome.take_name + " keeps changing under other ingests", {},
                      "let the other ingests finish, then ingest again");
        }
        continue;  // rolled back; decided again
      }
      for (std::size_t i = 0; i < objects.size(); ++i) {
        catalog.files().add_object({objects[i].sha256, objects[i].size, objects[i].path});
        catalog.files().remember_source({input.files[i],
                                         static_cast<std::int64_t>(source_stats[i].st_size),
                                         mtime_ns(source_stats[i]), objects[i].sha256});
      }
      for (const store::StoredObject& frames : sidecar_objects)
        catalog.files().add_object({frames.sha256, frames.size, frames.path});
      std::int64_t take_id = latest ? latest->id : 0;
      int version = latest ? latest->version : 1;
      std::vector<std::int64_t> stream_ids;
      if (outcome.change == TakeChange::added || outcome.change == TakeChange::new_version) {
        version = latest && outcome.change == TakeChange::new_version ? latest->version + 1 : 1;
        take_id = catalog.takes().add(
            {0, session.id, *line, *take, version, outcome.take_name, input.source, ""});
        for (store::StreamRecord s : kept) {
          s.take_id = take_id;
          stream_ids.push_back(catalog.streams().add(s));
        }
      } else {
        for (const store::StreamRecord& s : kept) stream_ids.push_back(s.id);
      }
      if (outcome.change != TakeChange::unchanged) {
        for (std::size_t k = 0; k < fresh.size(); ++k) {
          const formats::TakeStream& s = incoming[fresh[k]];
          store::StreamRecord record;
          record.take_id = take_id;
          record.kind = s.kind;
          record.file_name = s.file_name;
          record.sha256 = objects[fresh[k]].sha256;
          record.rate_hz = s.rate_hz;
          record.channels = s.channels;
          record.frames = s.frames;
          record.duration_s = s.duration_s;
          if (!s.starts.empty()) record.start_timecode = s.starts.front().timecode;
          record.timecode_source = s.starts.empty() ? s.timecode_problem : s.starts.front().source;
          record.details = s.details;
          stream_ids.push_back(catalog.streams().add(record));
        }
        catalog.takes().clear_warnings(take_id);
        for (std::size_t i = 0; i < streams.size(); ++i) {
          StreamPlacement placement = sync.streams[i];
          if (std::optional<store::OverrideRecord> by_hand =
                  catalog.streams().latest_override(stream_ids[i])) {
            placement.offset_s = by_hand->offset_s;
            placement.drift = by_hand->drift;
            placement.confidence = 1;
            placement.flagged = false;
            placement.method =
                "operator override by " + by_hand->operator_name + " at " + by_hand->at;
            placement.note = by_hand->reason;
          }
          catalog.streams().set_sync(sync_record(stream_ids[i], placement));
          for (const std::string& w : streams[i].warnings)
            catalog.takes().add_warning(take_id, streams[i].file_name + ": " + w);
          if (placement.flagged)
            catalog.takes().add_warning(take_id,
                                        streams[i].file_name + ": sync flagged: " + placement.note);
          if (placement.confidence < 0.5 && !placement.flagged)
            catalog.takes().add_warning(take_id, streams[i].file_name + ": " + placement.note);
        }
        for (const std::string& w : outcome.warnings) catalog.takes().add_warning(take_id, w);
      }
      crash_point("ingest.transaction");
      for (std::int64_t id : finished_journal) catalog.files().end_ingest(id);
      change.commit();
      copied.keep();
      break;
    }

    std::optional<store::TakeRecord> now = catalog.takes().latest(session.id, *line, *take);
    outcome.take_id = now->id;
    outcome.version = now->version;
    for (const store::StreamRecord& s : catalog.streams().of_take(now->id)) {
      IngestedStream out{s.kind, s.file_name, s.sha256, 0, false, {}};
      if (std::optional<store::ObjectRecord> object = catalog.files().find_object(s.sha256))
        out.size = object->size;
      for (std::size_t i = 0; i < objects.size(); ++i)
        if (objects[i].sha256 == s.sha256 && !objects[i].already_stored) out.new_file = true;
      if (std::optional<store::SyncRecord> placed = catalog.streams().sync(s.id)) {
        out.placement = {placed->offset_s,      placed->drift,  placed->confidence,
                         placed->time_of_day_s, placed->method, placed->flagged,
                         placed->note};
        outcome.flagged = outcome.flagged || placed->flagged;
      }
      outcome.streams.push_back(std::move(out));
    }
    for (const formats::TakeStream& s : incoming)
      for (const std::string& w : s.warnings) outcome.warnings.push_back(s.file_name + ": " + w);
    return outcome;
  } catch (...) {
    // The copies are removed by `copied`; the journal entry goes with them, as nothing of
    // this ingest remains to explain.
    try {
      catalog.files().end_ingest(journal);
    } catch (const Error&) {
    }
    throw;
  }
}

ResumeReport resume_interrupted_ingests(store::Store& store,
                                        const std::function<void(const std::string&)>& progress) {
  ResumeReport report;
  for (const store::PendingIngest& p : store.catalog().files().pending_ingests()) {
    if (process_running(p.pid)) continue;
    nlohmann::json j = nlohmann::json::parse(p.request, nullptr, false);
    if (j.is_discarded() || !j.contains("paths")) {
      report.failures.push_back("ingest #" + std::to_string(p.id) +
                                ": its journal entry is unreadable: " + p.request);
      continue;
    }
    IngestRequest request;
    request.session = p.session;
    request.paths = j["paths"].get<std::vector<std::string>>();
    if (j.contains("line")) request.line = j["line"].get<int>();
    if (j.contains("take")) request.take = j["take"].get<int>();
    request.operator_name = j.value("operator", "");
    request.tolerance_frames = j.value("tolerance_frames", 1.0);
    try {
      report.completed.push_back(ingest_take(store, request, progress));
    } catch (const Error& e) {
      report.failures.push_back("ingest #" + std::to_string(p.id) + " (started " + p.started_at +
                                "): " + e.what());
    }
  }
  return report;
}

void override_sync(store::Store& store, const std::string& session_name,
                   const std::string& take_name, const std::string& stream, double offset_s,
                   double drift, const std::string& operator_name, const std::string& reason) {
  store::Catalog& catalog = store.catalog();
  store::SessionRecord session = store::require_session(store, session_name);
  store::TakeRecord take = store::require_take(catalog, session, take_name);
  std::vector<store::StreamRecord> streams = catalog.streams().of_take(take.id);
  auto found = std::find_if(streams.begin(), streams.end(),
                            [&](const store::StreamRecord& s) { return s.file_name == stream; });
  if (found == streams.end()) {
    found = std::find_if(streams.begin(), streams.end(), [&](const store::StreamRecord& s) {
      return kStreamKindNames.find(stream) == s.kind;
    });
  }
  if (found == streams.end()) {
    std::string names;
    for (const store::StreamRecord& s : streams) names += (names.empty() ? "" : ", ") + s.file_name;
    ErrorPosition where;
    where.source = stream;
    throw Error(Errc::not_found, "take " + take.name + " has no stream " + stream, where,
                "its streams are: " + names);
  }
  sqlite::Transaction change(catalog.database());
  store::OverrideRecord record{found->id, offset_s, drift, operator_name, reason, store::utc_now()};
  catalog.streams().add_override(record);
  store::SyncRecord placed = catalog.streams().sync(found->id).value_or(store::SyncRecord{});
  placed.stream_id = found->id;
  placed.offset_s = offset_s;
  placed.drift = drift;
  placed.confidence = 1;
  placed.flagged = false;
  placed.method = "operator override by " + operator_name + " at " + record.at;
  placed.note = reason;
  catalog.streams().set_sync(placed);
  change.commit();
}

std::vector<std::vector<std::string>> group_into_takes(const std::vector<std::string>& paths) {
  std::vector<std::vector<std::string>> takes;
  std::vector<std::string> loose;
  for (const std::string& p : paths) {
    if (std::filesystem::is_directory(p)) {
      takes.push_back({p});
    } else {
      loose.push_back(p);
    }
  }
  if (!loose.empty()) takes.push_back(loose);
  return takes;
}

void mark_take(store::Store& store, const std::string& session_name, const std::string& take_name,
               store::TakeMark mark, const std::string& note, const std::string& operator_name) {
  store::Catalog& catalog = store.catalog();
  store::SessionRecord session = store::require_session(store, session_name);
  store::TakeRecord take = store::require_take(catalog, session, take_name);
  sqlite::Transaction change(catalog.database());
  catalog.takes().add_mark(take.id, {mark, note, operator_name, ""});
  change.commit();
}

std::vector<IngestOutcome> ingest_take_folders(store::Store& store, const std::string& session,
                                               const std::string& folder) {
  std::vector<std::string> takes;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.is_directory()) takes.push_back(entry.path().string());
  std::sort(takes.begin(), takes.end());
  std::vector<IngestOutcome> done;
  for (const std::string& take : takes) {
    IngestRequest r;
    r.session = session;
    r.paths = {take};
    done.push_back(ingest_take(store, r));
  }
  return done;
}

}  // namespace swh::ingest
