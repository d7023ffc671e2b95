// Performing a script take by take onto one timecode clock, with truth for every take.
#include "simulate/session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "author/grammar.hpp"
#include "author/network.hpp"
#include "author/script.hpp"
#include "core/file.hpp"
#include "core/json_text.hpp"
#include "core/media_time.hpp"
#include "core/sha256.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/ltc.hpp"
#include "simulate/camcorder.hpp"
#include "simulate/markers.hpp"
#include "simulate/motion.hpp"
#include "simulate/speech.hpp"
#include "simulate/truth.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

constexpr int kSampleRate = 48000;
constexpr double kLeadIn_s = 1.0;  // recording starts before the performer speaks
constexpr double kTail_s = 1.0;    // and runs on after
constexpr double kBetweenTakes_s = 5.0;

std::string take_name(int line, int take) {
  char name[32];
  std::snprintf(name, sizeof name, "S01_L%03d_T%02d", line, take);
  return name;
}

// Copies a finished take's files into the drop folder a piece at a time over `seconds`, so
// that they grow as a recorder writes them, then closes them.
void deliver(const std::filesystem::path& from, const std::filesystem::path& to, double seconds) {
  std::filesystem::create_directories(to);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(from)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> contents;
  std::vector<std::ofstream> outputs;
  for (const std::filesystem::path& f : files) {
    contents.push_back(read_file(f.string()));
    outputs.emplace_back(to / f.filename(), std::ios::binary | std::ios::trunc);
  }
  constexpr int kSteps = 20;
  for (int step = 1; step <= kSteps; ++step) {
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::size_t begin = contents[i].size() * static_cast<std::size_t>(step - 1) / kSteps;
      std::size_t end = contents[i].size() * static_cast<std::size_t>(step) / kSteps;
      outputs[i].write(contents[i].data() + begin, static_cast<std::streamsize>(end - begin));
      outputs[i].flush();
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds / kSteps));
  }
  for (std::size_t i = 0; i < files.size(); ++i)
    finish_writing(outputs[i], (to / files[i].filename()).string());
  std::filesystem::remove_all(from);
}

}  // namespace

SimulatedSession simulate_session(const SimulateOptions& options,
                                  const std::function<void(int, int)>& progress) {
  std::string grammar_text = read_file(options.grammar);
  author::Network network =
      author::compile_network(author::parse_grammar(grammar_text, options.grammar));
  author::Script script = author::write_script(network, {options.renditions, options.seed});
  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  if (ec) {
    ErrorPosition where;
    where.source = options.out;
    throw Error(Errc::io_error, "cannot create the session folder: " + ec.message(), where,
                "choose a writable place");
  }
  Timecode clock = Timecode::parse(options.start, options.rate);
  formats::BvhMotion skeleton = formats::read_bvh(options.skeleton);
  SimulatedSession session;
  nlohmann::json takes = nlohmann::json::array();
  const std::filesystem::path out(options.out);
  // In real time each take is made in a staging folder and then delivered at capture pace.
  const std::filesystem::path root = options.realtime ? out / ".staging" : out;
  int total = options.hours > 0 ? 0 : static_cast<int>(script.lines.size());
  int done = 0;
  double recorded_s = 0;
  std::map<std::string, int> takes_of_text;
  for (int pass = 0; pass == 0 || recorded_s < options.hours * 3600; ++pass) {
    for (const author::ScriptLine& line : script.lines) {
      if (pass > 0 && recorded_s >= options.hours * 3600) break;
      // What varies from take to take: the line, and which pass through the script this is.
      const std::uint64_t variation =
          static_cast<std::uint64_t>(line.number) + 100000u * static_cast<std::uint64_t>(pass);
      // Renditions of a line, and later passes through the script, are takes of the same words.
      int take = ++takes_of_text[author::path_text(network, line.edges)];
      std::vector<std::vector<std::string>> phrases;
      std::vector<int> phrase_edges;
      for (int e : line.edges) {
        const author::Edge& edge = network.edges[static_cast<std::size_t>(e)];
        if (edge.empty()) continue;
        phrases.push_back(edge.words);
        phrase_edges.push_back(e);
      }
      SpeechRendition speech =
          speak_line(phrases, vary_style(options.seed, static_cast<int>(variation)));

      // The recorder's file: lead-in, the line, a tail; LTC from the take's start on channel 2.
      std::size_t lead = static_cast<std::size_t>(kLeadIn_s * kSampleRate);
      std::size_t frames =
          lead + speech.samples.size() + static_cast<std::size_t>(kTail_s * kSampleRate);
      double duration = static_cast<double>(frames) / kSampleRate;
      std::int64_t video_frames =
          static_cast<std::int64_t>(std::ceil(duration * options.rate.fps.to_double())) + 2;
      std::vector<float> ltc = formats::encode_ltc(clock, video_frames, kSampleRate, 0.25f);
      std::vector<float> stereo(2 * frames, 0.0f);
      for (std::size_t i = 0; i < speech.samples.size(); ++i)
        stereo[2 * (lead + i)] = speech.samples[i];
      for (std::size_t i = 0; i < frames && i < ltc.size(); ++i) stereo[2 * i + 1] = ltc[i];

      std::string name = take_name(line.number, take);
      std::filesystem::create_directories(root / name);
      std::string audio = name + "/" + name + ".wav";
      std::int64_t start_sample =
          first_sample_of_frame(clock.frame_count(), options.rate, kSampleRate);
      formats::BroadcastWavOptions wav;
      wav.sample_rate = kSampleRate;
      wav.channels = 2;
      wav.bits = 24;
      wav.bext = formats::BroadcastExtension{
          "line " + std::to_string(line.number) + " take " + std::to_string(take),
          "swh simulate",
          name,
          options.date,
          "10:00:00",
          static_cast<std::uint64_t>(start_sample),
          1,
          "",
          "A=PCM,F=48000,W=24,M=stereo,T=swh simulate"};
      formats::IxmlMetadata ixml;
      ixml.project = "swh simulated session";
      ixml.scene = "S01";
      ixml.take = std::to_string(take);
      ixml.tape = "day1";
      ixml.note = "line " + std::to_string(line.number) + " (" + line.id + ")";
      ixml.timecode_rate = options.rate.fps.to_string() + (options.rate.fps.den == 1 ? "/1" : "");
      ixml.timecode_flag = options.rate.drop_frame ? "DF" : "NDF";
      wav.ixml = ixml;
      formats::write_broadcast_wav((root / audio).string(), stereo, wav);

      // Ground truth, in seconds from the first sample of the take's audio.
      TakeTruth truth;
      for (const SpokenWord& w : speech.words)
        truth.words.push_back(
            {w.text, w.start_s + kLeadIn_s, w.end_s + kLeadIn_s, w.phrase, w.accented});
      for (const SpokenPhone& p : speech.phones)
        truth.phones.push_back({p.phone, p.start_s + kLeadIn_s, p.end_s + kLeadIn_s, p.word});
      for (std::size_t p = 0; p < speech.phrases.size(); ++p) {
        const SpokenPhrase& phrase = speech.phrases[p];
        const author::Edge& edge = network.edges[static_cast<std::size_t>(phrase_edges[p])];
        truth.phrases.push_back({edge.id, edge.text(), phrase.start_s + kLeadIn_s,
                                 phrase.end_s + kLeadIn_s, phrase.accent_word,
                                 phrase.accent_s + kLeadIn_s});
      }
      truth.take = name;
      truth.line = line.number;
      truth.line_id = line.id;
      truth.take_number = take;
      truth.text = author::path_text(network, line.edges);
      truth.synthetic =
          "everything: speech by espeak-ng, LTC by libltc, gestures composed on a CMU capture's "
          "standing pose; timing from the synthesis";
      truth.speech_style = speech.style;
      truth.start_timecode = clock.to_string();
      truth.timecode_rate = options.rate.name();
      truth.samples_since_midnight = static_cast<std::int64_t>(start_sample);
      truth.streams[StreamKind::audio] = {
          name + ".wav", 0.0, 0.0, {{"sample_rate", kSampleRate}, {"channels", {"speech", "ltc"}}}};

      // The performer's motion over the same span, a gesture for each phrase on its accent.
      std::vector<PhraseCue> cues;
      for (std::size_t p = 0; p < speech.phrases.size(); ++p) {
        const author::Edge& edge = network.edges[static_cast<std::size_t>(phrase_edges[p])];
        cues.push_back({speech.phrases[p].start_s + kLeadIn_s, speech.phrases[p].end_s + kLeadIn_s,
                        speech.phrases[p].accent_s + kLeadIn_s, edge.content_key, edge.functions});
      }
      // The optical system runs its own 120 Hz frame clock, numbered from midnight: the take's
      // first frame is the first of that clock at or after the recorder's first sample, and the
      // skeleton solved from its markers shares its frames.
      constexpr std::int64_t kMotionHz = static_cast<std::int64_t>(kMotionRate);
      const std::int64_t first_frame = (start_sample * kMotionHz + kSampleRate - 1) / kSampleRate;
      const double motion_start_s =
          static_cast<double>(first_frame * kSampleRate - start_sample * kMotionHz) /
          static_cast<double>(kMotionHz * kSampleRate);
      SimulatedMotion motion = perform_gestures(skeleton, duration, cues,
                                                options.seed * 7919u + variation, motion_start_s);
      std::string motion_file = name + "/" + name + ".bvh";
      formats::write_bvh_file(motion.bvh, (root / motion_file).string());
      truth.gestures = motion.gestures;
      SimulatedMarkers markers =
          place_markers(motion.bvh, first_frame, options.seed * 104729u + variation);
      std::string marker_file = name + "/" + name + ".c3d";
      formats::write_c3d_file(markers.c3d, (root / marker_file).string(),
                              {formats::C3dProcessor::intel, formats::C3dStorage::real, 0});
      nlohmann::json gaps = nlohmann::json::array();
      for (const OcclusionGap& g : markers.gaps)
        gaps.push_back(
            {{"marker", g.marker}, {"first_frame", g.first_frame}, {"frames", g.frame_count}});
      truth.streams[StreamKind::markers] = {
          name + ".c3d",
          motion_start_s,
          0.0,
          {{"rate", kMotionRate},
           {"first_frame", first_frame},
           {"markers", markers.c3d.point_labels.size()},
           {"millimetres_per_skeleton_unit", markers.millimetres_per_unit},
           {"noise_mm", 0.4},
           {"gaps", gaps}}};
      truth.streams[StreamKind::motion] = {name + ".bvh",
                                           motion_start_s,
                                           0.0,
                                           {{"rate", kMotionRate}, {"skeleton", options.skeleton}}};

      // The camcorder: its own clock starts a little after the recorder and runs a little fast.
      std::mt19937_64 camera_rng(options.seed * 15485863u + variation);
      CamcorderOptions camera;
      camera.rate = options.rate == rates::fps29_97_df || options.rate == rates::fps29_97_ndf
                        ? options.rate
                        : rates::fps25;
      camera.offset_s = 0.1 + 0.3 * static_cast<double>(camera_rng() % 1000) / 1000.0;
      camera.drift = (static_cast<double>(camera_rng() % 161) - 80.0) * 1e-6;
      camera.motion_start_s = motion_start_s;
      std::vector<float> mono(stereo.size() / 2);
      for (std::size_t i = 0; i < mono.size(); ++i) mono[i] = stereo[2 * i];
      std::string video_file = name + "/" + name + "_cam.mov";
      CamcorderTruth cam = write_camcorder_take((root / video_file).string(), motion.bvh, mono,
                                                clock, camera, camera_rng());
      truth.streams[StreamKind::video] = {
          name + "_cam.mov",
          cam.offset_s,
          cam.drift,
          {{"rate", camera.rate.name()}, {"start", cam.start.to_string()}, {"frames", cam.frames}}};
      write_truth((root / name / "truth.json").string(), truth);

      session.takes.push_back(
          {line.number, take, name, audio, motion_file, marker_file, video_file, clock, duration});
      takes.push_back({{"take", name},
                       {"line", line.number},
                       {"take_number", take},
                       {"audio", audio},
                       {"motion", motion_file},
                       {"markers", marker_file},
                       {"video", video_file},
                       {"start", clock.to_string()},
                       {"duration_s", duration}});
      clock = Timecode::from_frame_count(
          clock.frame_count() + static_cast<std::int64_t>(std::ceil((duration + kBetweenTakes_s) *
                                                                    options.rate.fps.to_double())),
          options.rate);
      if (options.realtime)
        deliver(root / name, out / name, duration / std::max(options.speed, 1e-3));
      recorded_s += duration;
      if (progress) progress(++done, total);
    }
  }
  if (options.realtime) std::filesystem::remove_all(root);
  nlohmann::json manifest = {
      {"performer", options.performer},
      {"date", options.date},
      {"grammar", options.grammar},
      {"grammar_sha256", sha256_hex(grammar_text)},
      {"script",
       {{"renditions", options.renditions},
        {"seed", options.seed},
        {"lines", script.lines.size()}}},
      {"timecode_rate", options.rate.name()},
      {"hours", options.hours},
      {"mocap_origin", "00:00:00:00"},
      {"synthetic", "the whole session is simulated; see each take's truth.json"},
      {"takes", takes}};
  session.manifest = (out / "session.json").string();
  write_file(session.manifest, json_text(manifest, 2) + "\n");
  return session;
}

}  // namespace swh::simulate
