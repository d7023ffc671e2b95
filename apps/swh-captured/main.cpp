// swh-captured: the capture daemon of one session. Records every camera of the session into
// the take the operator starts (`swh capture start`) until it is stopped (capture/
// session_capture.hpp); logs to a file and to the systemd journal; one instance per session.
#include <systemd/sd-daemon.h>

#include <atomic>
#include <csignal>

#include <CLI/CLI.hpp>

#include "apps/daemon/daemon.hpp"
#include "capture/session_capture.hpp"

namespace {

std::atomic<bool> stop_requested{false};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swh-captured records a capture session's cameras (GigE and USB3 Vision through Aravis, "
      "V4L2 devices) into the takes the operator starts and stops, every frame on the session "
      "clock.",
      "swh-captured"};
  swh::daemon::Daemon daemon("swh-captured");
  daemon.add_options(app);
  app.footer(
      "Example:\n  swh-captured --session day1 --store /srv/swh\n"
      "  swh capture add-camera cam1 -s day1 --address 192.168.10.21 --fps 30\n"
      "  swh capture start -s day1 --line 3   ...   swh capture stop -s day1\n"
      "Systemd: swh-captured@.service (systemctl start swh-captured@day1). Writes each take\n"
      "into the session's drop folder, where swh-ingestd ingests it. Exit codes: 0 stopped,\n"
      "2 usage, 3 no such session or no drop folder, 4 I/O, 5 another swh-captured runs for the\n"
      "session.");
  if (const int parsed = swh::daemon::parse_command_line(app, argc, argv); parsed >= 0)
    return parsed;

  return daemon.run([&](swh::store::Store& store, spdlog::logger& logger) {
    swh::capture::SessionCaptureOptions options;
    options.session = daemon.session;
    options.log = [&logger](const std::string& text) { logger.info(text); };
    options.on_status = [](const std::string& status) {
      sd_notify(0, ("STATUS=" + status).c_str());
      if (sd_watchdog_enabled(0, nullptr) > 0) sd_notify(0, "WATCHDOG=1");
    };
    swh::capture::SessionCapture capture(store, options);
    std::signal(SIGTERM, [](int) { stop_requested = true; });
    std::signal(SIGINT, [](int) { stop_requested = true; });
    logger.info("watching session {} for takes to record", daemon.session);
    sd_notify(0, "READY=1");
    capture.run(stop_requested);
    sd_notify(0, "STOPPING=1");
    return 0;
  });
}
