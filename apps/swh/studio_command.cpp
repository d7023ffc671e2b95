// swh studio: the session in the browser (studio/studio_server.hpp) until Ctrl-C.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/swh/cli.hpp"
#include "apps/swh/store_options.hpp"
#include "apps/swh/until_stopped.hpp"
#include "core/file.hpp"
#include "store/session.hpp"
#include "studio/studio_server.hpp"
#include "swh/error.hpp"

namespace swh::cli {

void add_studio_command(CLI::App& app, GlobalOptions&) {
  struct Args {
    std::string session, store, bind = "127.0.0.1", token_file, pages = SWH_STUDIO_PAGES;
    int port = 8090;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "studio", "The session in the browser: the analysts' review of each take, live");
  cmd->add_option("--session,-s", args->session, "the session")->required();
  cmd->add_option("--port", args->port, "the port (0: any free one, printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--bind", args->bind,
                  "the address to listen on; any but 127.0.0.1 or ::1 needs the token")
      ->capture_default_str();
  cmd->add_option("--token-file", args->token_file,
                  "the token: read from this file, or written to it when it does not exist");
  cmd->add_option("--pages", args->pages, "the folder of the studio's pages (the build's)")
      ->capture_default_str();
  add_store_option(cmd, args->store);
  cmd->footer(
      "Examples:\n"
      "  swh studio -s day1                 # then open the printed address\n"
      "  swh studio -s day1 --bind 0.0.0.0 --port 8090 --token-file ~/.swh-studio-token\n"
      "Every change the page makes needs the session's token in its header; bound to an\n"
      "address other than 127.0.0.1 or ::1, every request needs it (the printed address carries\n"
      "it once, then the browser keeps it). Stops on Ctrl-C or SIGTERM. Exit code 0 when\n"
      "stopped; 2 a port outside 0..65535; 3 no such session; 4 the port cannot be bound or the\n"
      "token file read or written.");
  cmd->callback([args] {
    block_stop_signals();
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    studio::StudioOptions options{args->session, args->bind, args->port, "", args->pages};
    if (!args->token_file.empty()) {
      if (std::filesystem::exists(args->token_file)) {
        options.token = read_file(args->token_file);
        while (!options.token.empty() &&
               std::isspace(static_cast<unsigned char>(options.token.back())))
          options.token.pop_back();
      } else {
        options.token = studio::new_token();
        write_file(args->token_file, options.token + "\n");
        std::filesystem::permissions(args->token_file, std::filesystem::perms::owner_read |
                                                           std::filesystem::perms::owner_write);
      }
    }
    studio::StudioServer server(store, options);
    const int port = server.bind();
    const std::string host =
        args->bind.find(':') != std::string::npos ? "[" + args->bind + "]" : args->bind;
    const std::string link =
        studio::open_without_token(args->bind) ? "" : "?token=" + server.token();
    std::printf(
        "studio for session %s: review a take at http://%s:%d/take/TAKE%s (Ctrl-C "
        "stops)\n",
        args->session.c_str(), host.c_str(), port, link.c_str());
    std::printf("  the operator's page: http://%s:%d/%s\n", host.c_str(), port, link.c_str());
    for (const store::TakeRecord& take :
         store.catalog().takes().latest_versions(store::require_session(store, args->session).id))
      std::printf("  http://%s:%d/take/%s%s\n", host.c_str(), port, take.name.c_str(),
                  link.c_str());
    std::fflush(stdout);
    serve_until_stopped([&] { server.run(); }, [&] { server.stop(); },
                        [&] { return server.running(); });
  });
}

}  // namespace swh::cli
