// `swh capture add-camera | remove-camera | cameras | start | stop | status`: the session's
// cameras and the takes swh-captured records with them (capture/session_capture.hpp).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "apps/swh/store_options.hpp"
#include "capture/session_capture.hpp"
#include "core/json_text.hpp"
#include "store/session.hpp"
#include "store/session_json.hpp"
#include "swh/error.hpp"

namespace swh::cli {
namespace {

struct SessionArgs {
  std::string session, store;
};

void add_session_options(CLI::App* cmd, SessionArgs& args) {
  cmd->add_option("--session,-s", args.session, "the session")->required();
  add_store_option(cmd, args.store);
}

void add_camera_add(CLI::App* capture, GlobalOptions& options) {
  struct Args : SessionArgs {
    std::string name, address, device_id, device;
    capture::CameraSettings settings;
    double exposure_us = 0;
    bool no_check = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = capture->add_subcommand("add-camera", "Add a camera to the session");
  cmd->add_option("name", args->name, "its name: the stem of its files in every take (cam1)")
      ->required();
  add_session_options(cmd, *args);
  auto* address =
      cmd->add_option("--address", args->address, "a GigE Vision camera's IPv4 address");
  auto* id = cmd->add_option("--device-id", args->device_id,
                             "an Aravis device id (asks every interface: GigE discovery)");
  auto* v4l2 = cmd->add_option("--v4l2", args->device, "a V4L2 device: /dev/videoN");
  address->excludes(id)->excludes(v4l2);
  id->excludes(v4l2);
  cmd->add_option("--pixel-format", args->settings.pixel_format,
                  "the camera's name for it: Mono8, BayerRG8, MJPG, YUYV, GREY");
  cmd->add_option("--width", args->settings.width, "pixels")->check(CLI::PositiveNumber);
  cmd->add_option("--height", args->settings.height, "pixels")->check(CLI::PositiveNumber);
  cmd->add_option("--fps", args->settings.fps, "frames per second")->check(CLI::PositiveNumber);
  cmd->add_option("--exposure-us", args->exposure_us, "exposure, microseconds")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-check", args->no_check,
                "add it without opening it (a camera not connected yet)");
  cmd->add_flag("--json", options.json, "print the camera as stored");
  cmd->footer(
      "Examples:\n  swh capture add-camera cam1 -s day1 --address 192.168.10.21 --fps 30\n"
      "  swh capture add-camera cam2 -s day1 --v4l2 /dev/video0 --pixel-format MJPG\n"
      "The camera is opened and set once to check the settings (what it refuses is named with\n"
      "what it offers). Exit code 0; 2 no camera given; 3 no such session or camera; 4 the\n"
      "camera cannot be controlled; 5 a name the session's cameras have; 6 a setting refused.");
  cmd->callback([args, &options] {
    if (args->address.empty() && args->device_id.empty() && args->device.empty()) {
      throw CLI::RequiredError("--address, --device-id or --v4l2");
    }
    if (args->exposure_us > 0) args->settings.exposure_us = args->exposure_us;
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    const store::SessionRecord session = store::require_session(store, args->session);
    store::CameraRecord camera;
    camera.session_id = session.id;
    camera.name = args->name;
    camera.kind = args->device.empty() ? store::CameraKind::aravis : store::CameraKind::v4l2;
    camera.address = args->address;
    camera.device_id = args->device_id;
    camera.device = args->device;
    camera.settings = capture::settings_json(args->settings);
    std::string description = "not opened (--no-check)";
    if (!args->no_check) {
      const std::unique_ptr<capture::FrameSource> source = capture::open_camera(camera);
      description = source->description() + ": " + std::to_string(source->width()) + "x" +
                    std::to_string(source->height()) + " " +
                    std::string(capture::kPixelLayoutNames[source->layout()]) + " at " +
                    std::to_string(source->fps()) + " fps";
    }
    camera.id = store.catalog().capture().add_camera(camera);
    if (options.json) {
      nlohmann::json added(camera);
      added["checked"] = description;
      print_json(added);
      return;
    }
    std::printf("%s added to %s: %s\n", camera.name.c_str(), session.name.c_str(),
                description.c_str());
  });
}

void add_camera_remove(CLI::App* capture) {
  struct Args : SessionArgs {
    std::string name;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = capture->add_subcommand("remove-camera", "Take a camera out of the session");
  cmd->add_option("name", args->name, "the camera")->required();
  add_session_options(cmd, *args);
  cmd->footer(
      "Example:\n  swh capture remove-camera cam2 -s day1\n"
      "Takes it recorded keep its files. Exit code 0; 3 no such session or camera.");
  cmd->callback([args] {
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    const store::SessionRecord session = store::require_session(store, args->session);
    store.catalog().capture().remove_camera(session.id, args->name);
    std::printf("%s removed from %s\n", args->name.c_str(), session.name.c_str());
  });
}

void add_cameras_list(CLI::App* capture, GlobalOptions& options) {
  auto args = std::make_shared<SessionArgs>();
  CLI::App* cmd = capture->add_subcommand("cameras", "List the session's cameras");
  add_session_options(cmd, *args);
  cmd->add_flag("--json", options.json,
                "print [{camera, kind, address, device_id, device, settings}]");
  cmd->footer("Example:\n  swh capture cameras -s day1");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_only);
    const store::SessionRecord session = store::require_session(store, args->session);
    nlohmann::json out = nlohmann::json::array();
    for (const store::CameraRecord& c : store.catalog().capture().cameras(session.id)) {
      if (!options.json) {
        const std::string where = !c.address.empty()     ? c.address
                                  : !c.device_id.empty() ? c.device_id
                                                         : c.device;
        std::printf("%-8s %-6s %-20s %s\n", c.name.c_str(),
                    std::string(store::kCameraKindNames[c.kind]).c_str(), where.c_str(),
                    c.settings.c_str());
      }
      out.push_back(c);
    }
    if (options.json) print_json(out);
  });
}

void add_take_start(CLI::App* capture, GlobalOptions& options) {
  struct Args : SessionArgs {
    int line = 0, take = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = capture->add_subcommand("start", "Start recording a take with every camera");
  add_session_options(cmd, *args);
  cmd->add_option("--line", args->line, "the script line performed")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--take", args->take, "its take number (default: the line's next)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", options.json, "print {take, folder}");
  cmd->footer(
      "Example:\n  swh capture start -s day1 --line 3\n"
      "swh-captured (`swh-captured --session day1`) records every camera of the session into\n"
      "DROP/L003_T02/ until `swh capture stop`; swh-ingestd then ingests the take. Exit code 0;\n"
      "1 a line the script lacks; 3 no such session; 5 a take is already being recorded.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    const store::SessionRecord session = store::require_session(store, args->session);
    if (session.drop_folder.empty()) {
      throw Error(Errc::not_found, "session " + session.name + " has no drop folder", {},
                  "create the session with --drop-folder");
    }
    store::CaptureTable takes = store.catalog().capture();
    if (const auto open = takes.open_take(session.id)) {
      throw Error(
          Errc::conflict,
          "take " + std::filesystem::path(open->folder).filename().string() + " is being recorded",
          {}, "stop it first (`swh capture stop -s " + session.name + "`)");
    }
    if (!store.catalog().sessions().line(session.id, args->line)) {
      throw Error(Errc::invalid_argument,
                  "line " + std::to_string(args->line) + " is not in the session's script", {},
                  "`swh session status " + session.name + "` lists the lines");
    }
    int take = args->take;
    if (take == 0) {
      for (const store::TakeRecord& t : store.catalog().takes().all(session.id))
        if (t.line == args->line) take = std::max(take, t.take);
      for (const store::CaptureTakeRecord& t : takes.takes(session.id))
        if (t.line == args->line) take = std::max(take, t.take);
      ++take;
    }
    char name[32];
    std::snprintf(name, sizeof name, "L%03d_T%02d", args->line, take);
    store::CaptureTakeRecord record;
    record.session_id = session.id;
    record.line = args->line;
    record.take = take;
    record.folder = (std::filesystem::path(session.drop_folder) / name).string();
    takes.request_take(record);
    if (options.json) {
      print_json({{"take", name}, {"folder", record.folder}});
      return;
    }
    std::printf("recording %s into %s (swh-captured records it)\n", name, record.folder.c_str());
  });
}

void add_take_stop(CLI::App* capture) {
  auto args = std::make_shared<SessionArgs>();
  CLI::App* cmd = capture->add_subcommand("stop", "Stop recording the take");
  add_session_options(cmd, *args);
  cmd->footer(
      "Example:\n  swh capture stop -s day1\n"
      "Exit code 0; 3 no such session, or no take is being recorded.");
  cmd->callback([args] {
    store::Store store = open_store(args->store, store::Store::Mode::read_write);
    const store::SessionRecord session = store::require_session(store, args->session);
    const auto open = store.catalog().capture().open_take(session.id);
    if (!open) {
      throw Error(Errc::not_found, "no take is being recorded in " + session.name, {},
                  "start one with `swh capture start`");
    }
    store.catalog().capture().request_stop(open->id);
    std::printf("stopping %s\n", std::filesystem::path(open->folder).filename().string().c_str());
  });
}

void add_capture_status(CLI::App* capture, GlobalOptions& options) {
  auto args = std::make_shared<SessionArgs>();
  CLI::App* cmd = capture->add_subcommand("status", "What the cameras are doing");
  add_session_options(cmd, *args);
  cmd->add_flag("--json", options.json,
                "print {state, take, cameras[{camera, recording, measured_fps, frames, "
                "frames_lost, ...}], takes[]}");
  cmd->footer(
      "Example:\n  swh capture status -s day1\n"
      "Per camera: recording or idle, the measured fps, frames, frames lost and incomplete,\n"
      "packets resent and missing, the write rate; then each recorded take and what it lost.\n"
      "Exit code 0; 3 no such session; 5 when a take lost frames.");
  cmd->callback([args, &options] {
    store::Store store = open_store(args->store, store::Store::Mode::read_only);
    const store::SessionRecord session = store::require_session(store, args->session);
    nlohmann::json status = capture::read_capture_status(store, session.name);
    const nlohmann::json takes = store.catalog().capture().takes(session.id);
    bool lost = false;
    for (const nlohmann::json& t : takes) lost = lost || t["lost_frames"].get<bool>();
    if (lost) options.exit_code = exit_code_for(Errc::conflict);
    if (options.json) {
      print_json({{"daemon", status}, {"takes", takes}});
      return;
    }
    if (status.is_null()) {
      std::printf("swh-captured has not run for %s\n", session.name.c_str());
    } else {
      print_capture_status(status);
    }
    for (const nlohmann::json& t : takes)
      std::printf("%s  %s%s\n", t["take"].get<std::string>().c_str(),
                  t["stopped_at"].get<std::string>().empty() ? "recording" : "recorded",
                  t["lost_frames"].get<bool>() ? "  LOST FRAMES" : "");
  });
}

}  // namespace

void print_capture_status(const nlohmann::json& status) {
  std::printf("  swh-captured %s (%s)\n", status.value("state", "").c_str(),
              status.value("at", "").c_str());
  for (const nlohmann::json& c : status["cameras"]) {
    if (!c.value("recording", false)) {
      std::printf("    %-8s idle%s\n", c.value("camera", "").c_str(),
                  c.value("error", "").empty() ? "" : ("  " + c.value("error", "")).c_str());
      continue;
    }
    std::printf(
        "    %-8s recording  %.1f fps  %llu frames  %llu lost  %llu incomplete  "
        "%llu resent  %.1f MB/s%s\n",
        c.value("camera", "").c_str(), c.value("measured_fps", 0.0), c.value("frames", 0ull),
        c.value("frames_lost", 0ull), c.value("frames_incomplete", 0ull),
        c.value("resent_packets", 0ull), c.value("write_bytes_per_s", 0.0) / 1e6,
        c.value("lost_frames", false) ? "  LOST FRAMES" : "");
  }
}

void add_capture_commands(CLI::App& app, GlobalOptions& options) {
  CLI::App* capture = app.add_subcommand(
      "capture", "The session's cameras and the takes swh-captured records with them");
  capture->require_subcommand(1);
  add_camera_add(capture, options);
  add_camera_remove(capture);
  add_cameras_list(capture, options);
  add_take_start(capture, options);
  add_take_stop(capture);
  add_capture_status(capture, options);
}

}  // namespace swh::cli
