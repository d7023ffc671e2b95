// `swh probe FILE...`: what each capture file holds.
#include <cstdio>
#include <iostream>

#include "apps/swh/cli.hpp"
#include "formats/header_probe.hpp"
#include "formats/probe_report_json.hpp"
#include "swh/error.hpp"

namespace swh::cli {
namespace {

std::string names_preview(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < 8; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > 8) text += ", … (" + std::to_string(names.size() - 8) + " more)";
  return text;
}

void print_report(const formats::ProbeReport& r) {
  std::cout << r.path << ": " << r.format << "\n";
  for (const formats::ProbeStream& s : r.streams) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-9s %zu × %g Hz, %lld frames, %.3f s", s.kind.c_str(),
                  s.channels, s.rate_hz, static_cast<long long>(s.frames), s.duration_s);
    std::cout << line << (s.detail.empty() ? "" : "  (" + s.detail + ")") << "\n";
    if (!s.names.empty()) std::cout << "            " << names_preview(s.names) << "\n";
  }
  std::cout << "  timecode  "
            << (r.start_timecode ? *r.start_timecode + " from " + r.timecode_source
                                 : r.timecode_source)
            << "\n";
  for (const std::string& n : r.notes) std::cout << "  note      " << n << "\n";
  for (const std::string& w : r.warnings) std::cout << "  WARNING   " << w << "\n";
}

}  // namespace

void add_probe_command(CLI::App& app, GlobalOptions& options,
                       formats::ProbeReport (*probe)(const std::string& path)) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "probe", "Describe capture files: streams, rates, durations, names, timecode, problems");
  cmd->add_option("files", *files, "C3D, BVH, audio (WAV, BWF, RF64, FLAC, AIFF) or video files")
      ->required();
  cmd->add_flag("--json", options.json, "print a JSON array with one object per file");
  cmd->footer(
      "Examples:\n  swh probe take7.c3d\n  swh probe session/*.c3d session/*.bvh --json\n"
      "Exit code: 0 when every file was read; otherwise that of the first failure\n"
      "(the others are still described).");
  cmd->callback([files, &options, probe] {
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& path : *files) {
      try {
        formats::ProbeReport report = probe(path);
        if (options.json) {
          all.push_back(report);
        } else {
          print_report(report);
        }
      } catch (const Error& e) {
        if (options.exit_code == 0) options.exit_code = exit_code_for(e.code());
        if (options.json) {
          all.push_back(
              {{"path", path}, {"error", {{"code", errc_name(e.code())}, {"message", e.what()}}}});
        } else {
          std::cerr << "swh: error: " << e.what() << "\n";
        }
      }
    }
    if (options.json) print_json(all);
  });
}

}  // namespace swh::cli
