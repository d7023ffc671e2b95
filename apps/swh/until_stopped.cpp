#include "apps/swh/until_stopped.hpp"

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

namespace swh::cli {
namespace {

sigset_t stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  return signals;
}

}  // namespace

void block_stop_signals() {
  const sigset_t signals = stop_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
}

void serve_until_stopped(const std::function<void()>& serve, const std::function<void()>& stop,
                         const std::function<bool()>& running) {
  std::atomic<bool> ended = false;
  std::thread waiter([&] {
    const sigset_t signals = stop_signals();
    int received = 0;
    sigwait(&signals, &received);
    while (!running() && !ended) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    stop();
  });
  serve();
  ended = true;
  pthread_kill(waiter.native_handle(), SIGTERM);  // when the server stopped on its own
  waiter.join();
}

}  // namespace swh::cli
