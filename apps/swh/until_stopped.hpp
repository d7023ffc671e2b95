// A server command's life: it serves until Ctrl-C or SIGTERM. The signals are taken by a thread
// of their own and blocked everywhere else from before the server starts (its threads inherit
// that), so that no handler runs inside the server and none is missed while it starts.
#pragma once

#include <functional>

namespace swh::cli {

// Blocks SIGINT and SIGTERM in the calling thread; call before starting the server's threads.
void block_stop_signals();

// Runs `serve` (blocking) until a signal, then calls `stop`; `running` says when `serve` has
// started taking requests, so that a signal that came earlier is not lost.
void serve_until_stopped(const std::function<void()>& serve, const std::function<void()>& stop,
                         const std::function<bool()>& running);

}  // namespace swh::cli
