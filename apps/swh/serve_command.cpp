// swh serve: a folder of synthesized utterances (its index.html, WAVs, BVHs, timelines) over
// HTTP on the loopback interface only, for browsers that will not play a page from file://.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <httplib.h>

#include "apps/swh/cli.hpp"
#include "apps/swh/until_stopped.hpp"
#include "swh/error.hpp"

namespace swh::cli {

void add_serve_command(CLI::App& app, GlobalOptions&) {
  struct Args {
    std::string folder;
    int port = 8080;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Serve a folder of synthesized utterances to a browser, on 127.0.0.1 only");
  cmd->add_option("folder", args->folder, "the folder (make demo's out/, swh synth --out)")
      ->required();
  cmd->add_option("--port", args->port, "the port (0: any free one, printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->footer(
      "Examples:\n  swh serve out/              # then open http://127.0.0.1:8080/\n"
      "  swh serve out/ --port 0     # prints the port it got\n"
      "Serves files only, read-only, to this machine only (127.0.0.1); stops on Ctrl-C or\n"
      "SIGTERM. Exit code 0 when stopped; 2 a port outside 0..65535; 3 no such folder; 4 the\n"
      "port cannot be bound.");
  cmd->callback([args] {
    block_stop_signals();
    const std::filesystem::path folder(args->folder);
    if (!std::filesystem::is_directory(folder)) {
      throw Error(Errc::not_found, "no folder to serve", ErrorPosition::of(args->folder),
                  "give the folder `make demo` or `swh synth --out` wrote");
    }
    if (!std::filesystem::exists(folder / "index.html")) {
      std::fprintf(stderr,
                   "swh serve: %s has no index.html yet: `node web/make-index.mjs %s` makes it\n",
                   args->folder.c_str(), args->folder.c_str());
    }
    httplib::Server server;
    server.set_mount_point("/", folder.string());
    // The viewer's files; the rest go as octet streams.
    server.set_file_extension_and_mimetype_mapping("bvh", "text/plain");
    server.set_file_extension_and_mimetype_mapping("wav", "audio/wav");
    server.set_file_extension_and_mimetype_mapping("mp4", "video/mp4");
    const char* host = "127.0.0.1";
    int port = args->port;
    if (port == 0) {
      port = server.bind_to_any_port(host);
    } else if (!server.bind_to_port(host, port)) {
      port = -1;
    }
    if (port < 0) {
      throw Error(Errc::io_error,
                  "cannot listen on " + std::string(host) + ":" + std::to_string(args->port),
                  ErrorPosition{}, "choose another --port (or 0 for any free one)");
    }
    std::printf("serving %s at http://%s:%d/ (Ctrl-C stops)\n", args->folder.c_str(), host, port);
    std::fflush(stdout);
    serve_until_stopped([&] { server.listen_after_bind(); }, [&] { server.stop(); },
                        [&] { return server.is_running(); });
  });
}

}  // namespace swh::cli
