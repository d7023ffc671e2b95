// swh pitch: the f0 track of any audio file (prosody/pitch.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "ingest/audio.hpp"
#include "prosody/pitch.hpp"

namespace swh::cli {

void add_prosody_commands(CLI::App& app, GlobalOptions& options) {
  struct Args {
    std::string file;
    int channel = 1;
    prosody::PitchOptions pitch;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "pitch",
      "The f0 track of a recording (Boersma's autocorrelation method, as Praat's To Pitch (ac))");
  cmd->add_option("file", args->file, "the recording (WAV, BWF, FLAC, AIFF; any rate)")->required();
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
    const ingest::AudioInfo info = ingest::read_audio_info(args->file);
    if (args->channel < 1 || args->channel > info.channels)
      throw CLI::ValidationError(
          "--channel", args->file + " has " + std::to_string(info.channels) + " channel(s)");
    const prosody::PitchTrack track = prosody::track_pitch(
        ingest::read_audio_channel(args->file, args->channel - 1), info.sample_rate, args->pitch);
    if (options.json) {
      nlohmann::json frames = nlohmann::json::array();
      for (const prosody::PitchFrame& f : track.frames)
        frames.push_back({{"time_s", f.time_s}, {"f0_hz", f.f0_hz}, {"strength", f.strength}});
      print_json({{"file", args->file}, {"time_step_s", track.time_step_s}, {"frames", frames}});
      return;
    }
    std::printf("# time_s   f0_hz   strength\n");
    for (const prosody::PitchFrame& f : track.frames)
      std::printf("%8.4f %8.2f %8.4f\n", f.time_s, f.f0_hz, f.strength);
  });
}

}  // namespace swh::cli
