// Batch work on threads: each index handled once, by whichever worker is free, so that a
// result's place never depends on the thread count and the output is the same for any.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace swh {

// The threads to use for `threads` asked (0: one per core), never more than the work.
inline int worker_count(int threads, std::size_t work) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int asked = threads > 0 ? threads : cores;
  return static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(asked, work)));
}

// Calls fn(i) for every i < count on up to `threads` threads. The first exception any call
// throws (by index) is rethrown once all have finished.
template <typename Fn>
void parallel_for(std::size_t count, int threads, Fn&& fn) {
  std::vector<std::exception_ptr> failures(count);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        fn(i);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  const int workers = worker_count(threads, count);
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
  }
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

}  // namespace swh
