// `swh timecode`: restates an instant as timecode, frames, seconds and samples.
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "core/frame_rate.hpp"
#include "core/rational.hpp"
#include "core/time_conversion.hpp"

namespace swh::cli {

void add_timecode_command(CLI::App& app, GlobalOptions& options) {
  struct Args {
    std::string value;
    std::string rate;
    std::string from = "auto";
    std::string to = "all";
    std::int64_t sample_rate = 48000;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "timecode", "Convert an instant between SMPTE timecode, frames, seconds and samples");
  cmd->add_option("value", args->value,
                  "HH:MM:SS:FF (HH:MM:SS;FF drop-frame), a frame count, seconds (12.5 or "
                  "12.5s), or samples with --from samples")
      ->required();
  cmd->add_option("--rate,-r", args->rate,
                  "frame rate: 23.976 24 25 29.97df 29.97ndf 30 50 59.94df 59.94ndf 60, or a "
                  "ratio such as 30000/1001df")
      ->required();
  cmd->add_option("--from", args->from, "unit of the value (default: guessed)")
      ->check(CLI::IsMember({"auto", "timecode", "frames", "seconds", "samples"}));
  cmd->add_option("--to", args->to, "print only this unit (default: all)")
      ->check(CLI::IsMember({"all", "timecode", "frames", "seconds", "samples"}));
  cmd->add_option("--sample-rate", args->sample_rate, "audio rate in Hz for samples")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", options.json, "print one JSON object with every unit");
  cmd->footer(
      "Examples:\n"
      "  swh timecode 01:00:00;00 --rate 29.97df --to frames     # 107892\n"
      "  swh timecode 107892 --rate 29.97df                       # every unit\n"
      "  swh timecode 3917280000 --from samples --rate 25 --to timecode\n"
      "  swh timecode 12.5s --rate 23.976 --json");

  cmd->callback([args, &options] {
    FrameRate rate = FrameRate::parse(args->rate);
    TimeUnit unit =
        args->from == "auto" ? guess_time_unit(args->value) : parse_time_unit(args->from);
    TimeInUnits t = convert_time(args->value, unit, rate, args->sample_rate);
    std::string seconds = to_decimal_string(t.seconds);

    if (options.json) {
      nlohmann::json out = {
          {"input", args->value},
          {"rate", rate.name()},
          {"fps", rate.fps.to_string()},
          {"drop_frame", rate.drop_frame},
          {"timecode", t.timecode.to_string()},
          {"day", t.day},
          {"frames", t.frames},
          {"seconds", t.seconds.to_double()},
          {"seconds_exact", t.seconds.to_string()},
          {"sample_rate", args->sample_rate},
          {"samples", t.samples},
      };
      print_json(out);
      return;
    }
    if (args->to == "timecode") {
      std::cout << t.timecode.to_string() << "\n";
    } else if (args->to == "frames") {
      std::cout << t.frames << "\n";
    } else if (args->to == "seconds") {
      std::cout << seconds << "\n";
    } else if (args->to == "samples") {
      std::cout << t.samples << "\n";
    } else {
      std::cout << "timecode  " << t.timecode.to_string();
      if (t.day != 0) std::cout << "  (day " << (t.day > 0 ? "+" : "") << t.day << ")";
      std::cout << "\nrate      " << rate.name() << " (" << rate.fps.to_string() << " fps)\n"
                << "frames    " << t.frames << "\n"
                << "seconds   " << seconds << "\n"
                << "samples   " << t.samples << " at " << args->sample_rate << " Hz\n";
    }
  });
}

}  // namespace swh::cli
