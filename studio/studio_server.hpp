// `swh studio`: one HTTP server for one session (cpp-httplib), for its operator and analysts.
// It serves the session's pages, its state as JSON, its stored media, and takes the analysts'
// decisions. On 127.0.0.1 (the default) the pages are open to this machine; bound to any other
// address every request needs the session's token (header X-Swh-Token, or the cookie the page
// sets from ?token=), else 401. A request that changes anything needs the token in its header
// wherever the server listens, so that no link or form of another site can make a decision.
// Nothing outside the session is served: a medium is named by the SHA-256 of one of the
// session's own stored objects.
//
//   StudioServer studio(store, {"day1", "127.0.0.1", 8090, ""});
//   int port = studio.bind();  studio.run();   // until stop()
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "store/store.hpp"

namespace httplib {
class Server;
}

namespace swh::studio {

struct StudioOptions {
  std::string session;
  std::string bind = "127.0.0.1";
  int port = 8090;    // 0: any free port
  std::string token;  // empty: a new one, random
  std::string pages;  // the folder of the pages' files (index.html, review.html, studio.js)
};

// True for the addresses where the pages may be open without the token: this machine only.
bool open_without_token(const std::string& bind);

// 32 hexadecimal digits from the system's random source.
std::string new_token();

class StudioServer {
 public:
  StudioServer(store::Store& store, StudioOptions options);
  ~StudioServer();
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;

  // Throws swh::Error: not_found (the session), io_error (the address cannot be bound).
  // Returns the port.
  int bind();
  void run();  // serves until stop()
  void stop();
  bool running() const;
  const std::string& token() const { return options_.token; }
  // Changes with every change the server stores, every commit another process (swh-ingestd,
  // an import) makes to the catalog, and every status swh-captured or swh-ingestd writes: what
  // the pages poll to know when to fetch again.
  std::string version();

 private:
  void routes();
  store::Store& store_;
  StudioOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::mutex store_mutex_;          // the catalog is one connection: one request at a time uses it
  std::mutex browser_video_mutex_;  // one browser's copy of a video made at a time
  std::atomic<std::uint64_t> own_changes_{0};
};

}  // namespace swh::studio
