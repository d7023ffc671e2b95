// swh preview: an MP4 of a synthesized utterance (preview/utterance_preview.hpp).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "core/file.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "preview/utterance_preview.hpp"
#include "swh/error.hpp"

namespace swh::cli {

namespace {

// H.264's 4:2:0 pictures are made of whole 2x2 blocks: a size must be even.
const CLI::Validator kEvenPixels(
    [](std::string& value) {
      int pixels = 0;
      if (CLI::detail::lexical_cast(value, pixels) && pixels >= 64 && pixels <= 8192 &&
          pixels % 2 == 0)
        return std::string();
      return "an even number of pixels from 64 to 8192, not " + value;
    },
    "EVEN 64..8192");

}  // namespace

void add_preview_command(CLI::App& app, GlobalOptions&) {
  struct Args {
    std::string folder, out;
    preview::PreviewOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "preview", "Make a preview video of a synthesized utterance: skeleton, timeline, audio");
  cmd->add_option("folder", args->folder,
                  "where swh synth --out wrote utterance.wav, .bvh and .json")
      ->required();
  cmd->add_option("--out,-o", args->out, "the MP4 (default: FOLDER/utterance.mp4)");
  cmd->add_option("--width", args->options.width, "pixels (even)")
      ->check(kEvenPixels)
      ->capture_default_str();
  cmd->add_option("--height", args->options.height, "pixels (even)")
      ->check(kEvenPixels)
      ->capture_default_str();
  cmd->add_option("--fps", args->options.fps, "frames per second")
      ->check(CLI::Range(1, 240))
      ->capture_default_str();
  cmd->footer(
      "Examples:\n  swh synth --db units.sqlite -c ctx.json --out out/u1 && swh preview out/u1\n"
      "  swh preview out/u1 --out u1.mp4 --width 640 --height 360\n"
      "H.264 video of the skeleton from the front with the phrases, words, pitch peaks and\n"
      "strokes beneath and a cursor, AAC audio. Exit code 0; 1 a timeline that is not JSON or\n"
      "has no phrases; 2 an odd or out-of-range size or rate; 3 a file missing; 4 the MP4\n"
      "cannot be written.");
  cmd->callback([args] {
    const std::filesystem::path folder(args->folder);
    const std::string stem = (folder / "utterance").string();
    for (const char* ext : {".wav", ".bvh", ".json"}) {
      if (!std::filesystem::exists(stem + ext)) {
        throw Error(Errc::not_found, std::string("no utterance") + ext + " here",
                    ErrorPosition::of(args->folder), "give the folder `swh synth --out` wrote");
      }
    }
    nlohmann::json timeline;
    try {
      timeline = nlohmann::json::parse(read_file(stem + ".json"));
    } catch (const nlohmann::json::exception& e) {
      throw Error(Errc::parse_error, std::string("the timeline is not JSON: ") + e.what(),
                  ErrorPosition::of(stem + ".json"), "give the utterance.json swh synth wrote");
    }
    const std::string out = args->out.empty() ? stem + ".mp4" : args->out;
    preview::write_utterance_preview(
        formats::read_bvh(stem + ".bvh"), formats::read_audio_channel(stem + ".wav", 0),
        formats::read_audio_info(stem + ".wav").sample_rate, timeline, out, args->options);
    std::printf("%s\n", out.c_str());
  });
}

}  // namespace swh::cli
