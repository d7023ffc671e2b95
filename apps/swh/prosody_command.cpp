// swh pitch: the f0 track of any audio file (prosody/pitch.hpp); swh gestures: the hands'
// effort and the gestures proposed from it for a motion file (prosody/effort.hpp,
// prosody/gestures.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "formats/audio.hpp"
#include "formats/point_tracks.hpp"
#include "formats/probe.hpp"
#include "motion/forward_kinematics.hpp"
#include "prosody/effort.hpp"
#include "prosody/gestures.hpp"
#include "prosody/pitch.hpp"
#include "prosody/prosody_json.hpp"
#include "swh/error.hpp"

namespace swh::cli {

namespace {

struct GesturesArgs {
  std::string file;
  double bvh_metres_per_unit = 0.01;
  prosody::EffortOptions effort;
};

struct PitchArgs {
  std::string file;
  int channel = 1;
  prosody::PitchOptions pitch;
};

// A command that analyses one file, given first.
CLI::App* file_command(CLI::App& app, const char* name, const char* what, std::string& file,
                       const char* file_help) {
  CLI::App* cmd = app.add_subcommand(name, what);
  cmd->add_option("file", file, file_help)->required();
  return cmd;
}

void add_gestures_command(CLI::App& app, GlobalOptions& options) {
  auto args = std::make_shared<GesturesArgs>();
  CLI::App* cmd = file_command(
      app, "gestures",
      "The gestures a motion file's hands make: strokes with their phases, from effort", args->file,
      "the motion (C3D markers or BVH skeleton)");
  cmd->add_option("--left-hand", args->effort.left_hand,
                  "the left hand's points (else found by name: LWRA, LFIN, LHAN, LeftHand, ...)")
      ->delimiter(',');
  cmd->add_option("--right-hand", args->effort.right_hand, "the right hand's points")
      ->delimiter(',');
  cmd->add_option("--cutoff", args->effort.cutoff_hz, "low-pass of the positions, Hz")
      ->capture_default_str();
  cmd->add_option("--bvh-unit", args->bvh_metres_per_unit, "metres per BVH unit")
      ->capture_default_str();
  cmd->add_flag("--json", options.json,
                "print {hands[{side, points, peak_speed_m_s}], gaps, notes, gestures[...]}");
  cmd->footer(
      "Examples:\n"
      "  swh gestures take.c3d                     # stroke peak, score, phases per gesture\n"
      "  swh gestures take.c3d --left-hand Sub:LWRA,Sub:LWRB --json\n"
      "  swh gestures take.bvh --bvh-unit 0.0254   # a skeleton in inches");
  cmd->callback([args, &options] {
    const std::optional<StreamKind> kind = formats::recognise_stream(args->file);
    if (kind != StreamKind::markers && kind != StreamKind::motion)
      throw Error(Errc::unsupported, "not a motion file", ErrorPosition::of(args->file),
                  "give a C3D or BVH file");
    const PointTracks tracks =
        kind == StreamKind::markers
            ? formats::point_tracks(formats::read_c3d(args->file))
            : motion::joint_tracks(formats::read_bvh(args->file), args->bvh_metres_per_unit);
    const prosody::Effort effort = prosody::motion_effort(tracks, args->effort);
    const std::vector<prosody::GestureProposal> gestures = prosody::propose_gestures(effort);
    if (options.json) {
      print_json({{"file", args->file},
                  {"rate_hz", effort.rate_hz},
                  {"hands", effort.hands},
                  {"gaps", effort.gaps},
                  {"notes", effort.notes},
                  {"gestures", gestures}});
      return;
    }
    for (const prosody::HandEffort& h : effort.hands) {
      std::printf("%s hand:", prosody::kSideNames[h.side].data());
      for (const std::string& l : h.labels) std::printf(" %s", l.c_str());
      std::printf("\n");
    }
    for (const std::string& n : effort.notes) std::printf("note: %s\n", n.c_str());
    if (!effort.gaps.empty())
      std::printf("%zu occluded stretches filled in (--json lists them)\n", effort.gaps.size());
    std::printf(
        "# side   peak_s  score  preparation    stroke         hold           retraction\n");
    for (const prosody::GestureProposal& g : gestures)
      std::printf("%-6s %7.3f  %5.2f  %6.3f-%6.3f  %6.3f-%6.3f  %6.3f-%6.3f  %6.3f-%6.3f\n",
                  prosody::kSideNames[g.side].data(), g.stroke_peak_s, g.score,
                  g.preparation_start_s, g.stroke_start_s, g.stroke_start_s, g.stroke_end_s,
                  g.stroke_end_s, g.hold_end_s, g.hold_end_s, g.retraction_end_s);
  });
}

void add_pitch_command(CLI::App& app, GlobalOptions& options) {
  auto args = std::make_shared<PitchArgs>();
  CLI::App* cmd = file_command(
      app, "pitch",
      "The f0 track of a recording (Boersma's autocorrelation method, as Praat's To Pitch (ac))",
      args->file, "the recording (WAV, BWF, FLAC, AIFF; any rate)");
  cmd->add_option("--channel", args->channel, "the channel to analyse (1-based)")
      ->capture_default_str();
  prosody::PitchOptions& p = args->pitch;
  cmd->add_option("--time-step", p.time_step_s, "seconds between frames (0: 0.75 / floor)")
      ->capture_default_str();
  cmd->add_option("--floor", p.floor_hz, "pitch floor, Hz")->capture_default_str();
  cmd->add_option("--ceiling", p.ceiling_hz, "pitch ceiling, Hz")->capture_default_str();
  cmd->add_option("--max-candidates", p.max_candidates, "candidates per frame")
      ->capture_default_str();
  cmd->add_option("--silence-threshold", p.silence_threshold, "")->capture_default_str();
  cmd->add_option("--voicing-threshold", p.voicing_threshold, "")->capture_default_str();
  cmd->add_option("--octave-cost", p.octave_cost, "")->capture_default_str();
  cmd->add_option("--octave-jump-cost", p.octave_jump_cost, "")->capture_default_str();
  cmd->add_option("--voiced-unvoiced-cost", p.voiced_unvoiced_cost, "")->capture_default_str();
  cmd->add_flag("--json", options.json, "print {time_step_s, frames: [{time_s, f0_hz, strength}]}");
  cmd->footer(
      "Examples:\n"
      "  swh pitch sa1.wav                         # time, f0 (0 when unvoiced), strength\n"
      "  swh pitch take.wav --floor 100 --ceiling 500 --json\n"
      "The defaults are Praat's To Pitch (ac): 0, 75, 15, no, 0.03, 0.45, 0.01, 0.35, 0.14, 600.");
  cmd->callback([args, &options] {
    const formats::AudioInfo info = formats::read_audio_info(args->file);
    if (args->channel < 1 || args->channel > info.channels)
      throw CLI::ValidationError(
          "--channel", args->file + " has " + std::to_string(info.channels) + " channel(s)");
    const prosody::PitchTrack track = prosody::track_pitch(
        formats::read_audio_channel(args->file, args->channel - 1), info.sample_rate, args->pitch);
    if (options.json) {
      print_json(
          {{"file", args->file}, {"time_step_s", track.time_step_s}, {"frames", track.frames}});
      return;
    }
    std::printf("# time_s   f0_hz   strength\n");
    for (const prosody::PitchFrame& f : track.frames)
      std::printf("%8.4f %8.2f %8.4f\n", f.time_s, f.f0_hz, f.strength);
  });
}

}  // namespace

void add_prosody_commands(CLI::App& app, GlobalOptions& options) {
  add_pitch_command(app, options);
  add_gestures_command(app, options);
}

}  // namespace swh::cli
