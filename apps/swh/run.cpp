// What both swh programs share: the command line's description, and how a parse and a run end
// in a message and an exit code.
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "core/file.hpp"
#include "core/json_text.hpp"
#include "swh/error.hpp"
#include "swh/version.hpp"

namespace {

void print_error(const swh::Error& e, bool json) {
  if (json) {
    nlohmann::json where = nlohmann::json::object();
    const swh::ErrorPosition& at = e.where();
    if (!at.source.empty()) where["source"] = at.source;
    if (at.byte_offset) where["byte_offset"] = *at.byte_offset;
    if (at.line) where["line"] = *at.line;
    if (at.column) where["column"] = *at.column;
    if (at.frame) where["frame"] = *at.frame;
    if (at.time_s) where["time_s"] = *at.time_s;
    nlohmann::json error = {{"code", swh::errc_name(e.code())},
                            {"message", e.message()},
                            {"where", where},
                            {"hint", e.hint()}};
    std::cerr << swh::json_text({{"error", error}}) << "\n";
    return;
  }
  std::cerr << "swh: error: " << e.what() << "\n";
}

}  // namespace

void swh::cli::describe_swh(CLI::App& app) {
  app.description(
      "swh builds animated conversational characters from recordings of human "
      "performance: grammar to script, capture ingest and sync, alignment, analysis, "
      "unit database and synthesis.");
  app.name("swh");
  app.set_version_flag("--version", "swh " SWH_VERSION_STRING);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  swh timecode 01:00:00;00 --rate 29.97df --to frames\n"
      "  swh timecode 107892 --rate 29.97df --json\n"
      "  swh grammar script fixtures/grammars/tutor.grammar\n"
      "  swh grammar generate tutor.grammar --context cxt.json\n"
      "  swh session create day1 --grammar tutor.grammar --drop-folder /srv/drop\n"
      "  swh ingest /srv/drop/S01_L001_T01 --session day1\n"
      "  swh session status day1 --watch\n"
      "  swh pitch take.wav --json\n"
      "\nRun 'swh COMMAND --help' for a command's options. Exit codes: docs/cli.md.");
}

int swh::cli::run_swh(CLI::App& app, GlobalOptions& options, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  } catch (const swh::Error& e) {
    print_error(e, options.json);
    return swh::cli::exit_code_for(e.code());
  } catch (const std::filesystem::filesystem_error& e) {
    const swh::Error error = swh::file_system_error(e);
    print_error(error, options.json);
    return swh::cli::exit_code_for(error.code());
  } catch (const std::exception& e) {
    std::cerr << "swh: internal error: " << e.what()
              << " (this is a bug in swh; please report it with the command you ran)\n";
    return kInternal;
  }
  return options.exit_code;
}

int swh::cli::exit_code_for(swh::Errc code) {
  switch (code) {
    case swh::Errc::invalid_argument:
    case swh::Errc::parse_error:
    case swh::Errc::format_error:
      return kInvalidInput;
    case swh::Errc::not_found:
      return kNotFound;
    case swh::Errc::io_error:
      return kIoError;
    case swh::Errc::conflict:
      return kConflict;
    case swh::Errc::unsupported:
      return kUnsupported;
  }
  return kInternal;
}

void swh::cli::print_json(const nlohmann::json& value) {
  std::cout << swh::json_text(value, 2) << "\n";
}
