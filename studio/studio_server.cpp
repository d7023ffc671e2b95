// The studio's HTTP server: its token, its routes, its media.
#include "studio/studio_server.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include "capture/session_capture.hpp"
#include "core/file.hpp"
#include "core/json_text.hpp"
#include "formats/browser_video.hpp"
#include "review/agreement.hpp"
#include "review/review_status_json.hpp"
#include "review/take_analysis.hpp"
#include "store/session.hpp"
#include "store/session_json.hpp"
#include "studio/decisions.hpp"
#include "studio/take_view.hpp"
#include "swh/error.hpp"

// Last: it includes <resolv.h>, whose _res macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace swh::studio {
namespace {

constexpr const char* kTokenHeader = "X-Swh-Token";
constexpr const char* kTokenCookie = "swh_token";

// Compared in time that does not depend on where they first differ.
bool same_token(const std::string& presented, const std::string& token) {
  if (presented.size() != token.size()) return false;
  unsigned char differ = 0;
  for (std::size_t i = 0; i < token.size(); ++i)
    differ |= static_cast<unsigned char>(presented[i] ^ token[i]);
  return differ == 0;
}

std::string cookie_value(const httplib::Request& request, const std::string& name) {
  const std::string cookies = request.get_header_value("Cookie");
  const std::string wanted = name + "=";
  for (std::size_t at = 0; at < cookies.size();) {
    while (at < cookies.size() && (cookies[at] == ' ' || cookies[at] == ';')) ++at;
    const std::size_t end = std::min(cookies.find(';', at), cookies.size());
    if (cookies.compare(at, wanted.size(), wanted) == 0)
      return cookies.substr(at + wanted.size(), end - at - wanted.size());
    at = end;
  }
  return {};
}

// A body as it is: cpp-httplib as Debian builds it would compress text with brotli at its
// highest quality, which costs a second for the review page's script and a 60 s take's JSON —
// far more than sending them whole takes on any network the studio is meant for.
void send_whole(httplib::Response& response, std::string body, const std::string& type) {
  auto shared = std::make_shared<const std::string>(std::move(body));
  response.set_content_provider(
      shared->size(), type,
      [shared](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
        sink.write(shared->data() + offset, std::min(length, shared->size() - offset));
        return true;
      });
}

void send_json(httplib::Response& response, const nlohmann::json& body, int status = 200) {
  response.status = status;
  response.set_header("Cache-Control", "no-store");
  send_whole(response, json_text(body), "application/json");
}

int status_for(Errc code) {
  switch (code) {
    case Errc::invalid_argument:
    case Errc::parse_error:
    case Errc::format_error:
      return 400;
    case Errc::not_found:
      return 404;
    case Errc::conflict:
      return 409;
    default:
      return 500;
  }
}

void send_error(httplib::Response& response, const Error& e) {
  send_json(response, {{"error", e.message()}, {"where", e.where().source}, {"hint", e.hint()}},
            status_for(e.code()));
}

std::string media_type(const std::string& file_name) {
  const std::string extension = file_name.substr(std::min(file_name.rfind('.'), file_name.size()));
  static const std::map<std::string, std::string> types = {
      {".wav", "audio/wav"},        {".WAV", "audio/wav"},
      {".bwf", "audio/wav"},        {".mp4", "video/mp4"},
      {".MP4", "video/mp4"},        {".mov", "video/quicktime"},
      {".mkv", "video/x-matroska"}, {".webm", "video/webm"},
      {".bvh", "text/plain"},       {".c3d", "application/octet-stream"}};
  const auto found = types.find(extension);
  return found == types.end() ? "application/octet-stream" : found->second;
}

// The file at `path` with byte ranges (cpp-httplib answers a Range request from the provider).
void serve_file(httplib::Response& r, const std::string& path, const std::string& type) {
  const auto size = static_cast<std::size_t>(std::filesystem::file_size(path));
  r.set_content_provider(size, type,
                         [path](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                           std::ifstream in(path, std::ios::binary);
                           in.seekg(static_cast<std::streamoff>(offset));
                           std::string chunk(std::min<std::size_t>(length, 1 << 16), '\0');
                           in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
                           if (in.gcount() <= 0) return false;
                           sink.write(chunk.data(), static_cast<std::size_t>(in.gcount()));
                           return true;
                         });
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

}  // namespace

bool open_without_token(const std::string& bind) {
  return bind == "127.0.0.1" || bind == "::1" || bind == "localhost";
}

std::string new_token() {
  std::random_device source;  // the system's, /dev/urandom on Linux
  std::string token;
  char digits[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(digits, sizeof digits, "%08x", source());
    token += digits;
  }
  return token;
}

StudioServer::StudioServer(store::Store& store, StudioOptions options)
    : store_(store), options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {
  if (options_.token.empty()) options_.token = new_token();
}

StudioServer::~StudioServer() = default;

std::string StudioServer::version() {
  const std::lock_guard<std::mutex> hold(store_mutex_);
  sqlite::Statement query = store_.catalog().database().prepare("PRAGMA data_version");
  std::string version =
      std::to_string(query.step() ? query.column_int(0) : 0) + "." + std::to_string(own_changes_);
  for (const std::string& status :
       {capture::capture_status_path(store_, options_.session),
        store_.root() + "/logs/ingestd-" + options_.session + ".status"}) {
    std::error_code missing;
    const auto written = std::filesystem::last_write_time(status, missing);
    version +=
        "." + (missing ? std::string("0") : std::to_string(written.time_since_epoch().count()));
  }
  return version;
}

int StudioServer::bind() {
  store::require_session(store_, options_.session);
  routes();
  const int port = options_.port == 0 ? server_->bind_to_any_port(options_.bind)
                   : server_->bind_to_port(options_.bind, options_.port) ? options_.port
                                                                         : -1;
  if (port < 0) {
    throw Error(Errc::io_error,
                "cannot listen on " + options_.bind + ":" + std::to_string(options_.port), {},
                "choose another --port (0: any free one) or --bind address");
  }
  return port;
}

void StudioServer::run() {
  server_->listen_after_bind();
}

void StudioServer::stop() {
  server_->stop();
}

bool StudioServer::running() const {
  return server_->is_running();
}

void StudioServer::routes() {
  const bool open = open_without_token(options_.bind);
  server_->set_pre_routing_handler([this, open](const httplib::Request& request,
                                                httplib::Response& response) {
    const bool by_header = same_token(request.get_header_value(kTokenHeader), options_.token);
    const bool by_link =
        request.has_param("token") && same_token(request.get_param_value("token"), options_.token);
    const bool by_cookie = same_token(cookie_value(request, kTokenCookie), options_.token);
    const bool reads = request.method == "GET" || request.method == "HEAD";
    if ((!reads && !by_header) || (!open && !by_header && !by_link && !by_cookie)) {
      send_json(response,
                {{"error", reads ? "this studio needs its token"
                                 : "a change needs the token in "
                                   "its X-Swh-Token header"},
                 {"hint", "open the address `swh studio` printed, with its ?token="}},
                401);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (by_link)
      response.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + options_.token +
                                            "; Path=/; HttpOnly; SameSite=Strict");
    return httplib::Server::HandlerResponse::Unhandled;
  });

  // Every handler holds the store for its whole request, and answers an swh::Error with its
  // message (400, 404, 409), never with the server's own failure.
  auto guarded = [this](auto handler) {
    return [this, handler](const httplib::Request& request, httplib::Response& response) {
      const std::lock_guard<std::mutex> hold(store_mutex_);
      try {
        handler(request, response);
      } catch (const Error& e) {
        send_error(response, e);
      } catch (const nlohmann::json::exception& e) {
        send_json(response, {{"error", std::string("the request's JSON: ") + e.what()}}, 400);
      }
    };
  };
  auto take_named = [this](const httplib::Request& request) {
    const store::SessionRecord session = store::require_session(store_, options_.session);
    return store::require_take(store_.catalog(), session, request.matches[1]);
  };

  // The pages: the review page of a take carries its token (no other site can read it), so that
  // its decisions can name it in their header.
  server_->Get(R"(/take/([A-Za-z0-9_]+))",
               guarded([this, take_named](const httplib::Request& request, httplib::Response& r) {
                 const store::TakeRecord take = take_named(request);
                 std::string page = read_file(options_.pages + "/review.html");
                 replace_all(page, "{{token}}", options_.token);
                 replace_all(page, "{{take}}", take.name);
                 r.set_header("Cache-Control", "no-store");
                 send_whole(r, page, "text/html; charset=utf-8");
               }));
  server_->Get("/", guarded([this](const httplib::Request&, httplib::Response& r) {
                 std::string page = read_file(options_.pages + "/operator.html");
                 replace_all(page, "{{token}}", options_.token);
                 replace_all(page, "{{session}}", options_.session);
                 r.set_header("Cache-Control", "no-store");
                 send_whole(r, page, "text/html; charset=utf-8");
               }));
  server_->Get(R"(/studio/(review|operator)\.js)",
               [this](const httplib::Request& request, httplib::Response& r) {
                 try {
                   send_whole(r, read_file(options_.pages + "/" + request.matches[1].str() + ".js"),
                              "application/javascript");
                 } catch (const Error& e) {
                   send_error(r, e);
                 }
               });
  server_->Get("/api/version", [this](const httplib::Request&, httplib::Response& response) {
    send_json(response, {{"version", version()}});
  });
  server_->Get("/api/session", guarded([this](const httplib::Request&, httplib::Response& r) {
                 send_json(r,
                           {{"session", store::session_status(store_, options_.session)},
                            {"review", review::review_status(store_, options_.session)},
                            {"capture", capture::read_capture_status(store_, options_.session)}});
               }));
  // ?analysts=A,B[&tolerance_ms=50]
  server_->Get(
      "/api/agreement", guarded([this](const httplib::Request& request, httplib::Response& r) {
        const std::string names = request.get_param_value("analysts");
        const std::size_t comma = names.find(',');
        if (comma == std::string::npos || names.find(',', comma + 1) != std::string::npos)
          throw Error(Errc::invalid_argument,
                      "?analysts= names two analysts, A,B, not '" + names + "'");
        double tolerance_ms = 50;
        if (request.has_param("tolerance_ms")) {
          const std::string text = request.get_param_value("tolerance_ms");
          char* end = nullptr;
          tolerance_ms = std::strtod(text.c_str(), &end);
          if (text.empty() || *end != '\0') tolerance_ms = -1;
        }
        if (!(tolerance_ms >= 0 && tolerance_ms <= 1000))
          throw Error(Errc::invalid_argument, "?tolerance_ms= is 0 to 1000");
        send_json(r, review::review_agreement(store_, options_.session, names.substr(0, comma),
                                              names.substr(comma + 1), tolerance_ms / 1000));
      }));
  server_->Get(R"(/api/take/([A-Za-z0-9_]+))",
               guarded([this, take_named](const httplib::Request& request, httplib::Response& r) {
                 const store::TakeRecord take = take_named(request);
                 send_json(r, take_view(store_, review::analyse_take(store_, take)));
               }));
  server_->Get(R"(/api/take/([A-Za-z0-9_]+)/speech\.wav)",
               guarded([this, take_named](const httplib::Request& request, httplib::Response& r) {
                 const std::string wav =
                     speech_wav(review::read_take_sound(store_, take_named(request)));
                 r.set_header("Cache-Control", "no-store");
                 send_whole(r, wav, "audio/wav");
               }));
  server_->Get(R"(/api/take/([A-Za-z0-9_]+)/items)",
               guarded([this, take_named](const httplib::Request& request, httplib::Response& r) {
                 send_json(r, items_view(store_.catalog(), take_named(request)));
               }));
  server_->Get(R"(/api/take/([A-Za-z0-9_]+)/items/([pi][0-9]+)/changes)",
               guarded([this, take_named](const httplib::Request& request, httplib::Response& r) {
                 send_json(r,
                           item_changes(store_.catalog(), take_named(request), request.matches[2]));
               }));
  server_->Post(R"(/api/take/([A-Za-z0-9_]+)/decisions)",
                guarded([this, take_named](const httplib::Request& request, httplib::Response& r) {
                  const store::TakeRecord take = take_named(request);
                  std::string analyst;
                  const review::PlannedChange change = parse_decision(
                      store_.catalog(), take, nlohmann::json::parse(request.body), analyst);
                  const nlohmann::json item =
                      store_decision(store_.catalog(), take, change, analyst);
                  ++own_changes_;
                  send_json(r, {{"item", item}});
                }));
  // A medium: one of the session's own objects, its takes' streams and the skeletons solved from
  // them. Returns its path and file name, or answers 404 and returns nothing.
  auto session_medium = [this](const std::string& sha, httplib::Response& r,
                               const char* only_kind =
                                   nullptr) -> std::optional<std::pair<std::string, std::string>> {
    sqlite::Statement owned = store_.catalog().database().prepare(
        "SELECT s.file_name, s.kind FROM streams s JOIN takes t ON t.id = s.take_id JOIN sessions "
        "n ON n.id = t.session_id WHERE n.name = ?1 AND s.sha256 = ?2 UNION ALL SELECT "
        "'solved.bvh', 'motion' FROM solved_motions m JOIN takes t ON t.id = m.take_id JOIN "
        "sessions n ON n.id = t.session_id WHERE n.name = ?1 AND m.sha256 = ?2 LIMIT 1");
    owned.bind(1, options_.session).bind(2, sha);
    const bool found = owned.step() && (!only_kind || owned.column_text(1) == only_kind);
    const std::optional<store::ObjectRecord> object =
        found ? store_.catalog().files().find_object(sha) : std::nullopt;
    if (!object) {
      send_json(r, {{"error", "no medium " + sha + " in session " + options_.session}}, 404);
      return std::nullopt;
    }
    return std::pair{store_.absolute(object->path), owned.column_text(0)};
  };
  server_->Get(R"(/media/([0-9a-f]{64}))",
               guarded([session_medium](const httplib::Request& request, httplib::Response& r) {
                 if (const auto medium = session_medium(request.matches[1], r))
                   serve_file(r, medium->first, media_type(medium->second));
               }));
  // A video as the browser plays it (VP8 in WebM), made on first asking and kept in the store's
  // cache; made outside the store's lock, so that the pages go on meanwhile.
  server_->Get(R"(/media/([0-9a-f]{64})/browser\.webm)",
               [this, session_medium](const httplib::Request& request, httplib::Response& r) {
                 const std::string sha = request.matches[1];
                 std::optional<std::pair<std::string, std::string>> medium;
                 {
                   const std::lock_guard<std::mutex> hold(store_mutex_);
                   medium = session_medium(sha, r, "video");
                 }
                 if (!medium) return;
                 const std::string copy = store_.root() + "/cache/browser/" + sha + ".webm";
                 try {
                   const std::lock_guard<std::mutex> one_at_a_time(browser_video_mutex_);
                   std::error_code missing;
                   if (!std::filesystem::exists(copy, missing)) {
                     std::filesystem::create_directories(std::filesystem::path(copy).parent_path());
                     formats::write_browser_video(medium->first, copy);
                   }
                   serve_file(r, copy, "video/webm");
                 } catch (const Error& e) {
                   send_error(r, e);
                 } catch (const std::exception& e) {  // the file system's or OpenCV's
                   send_json(r, {{"error", std::string("the browser's copy: ") + e.what()}}, 500);
                 }
               });
}

}  // namespace swh::studio
