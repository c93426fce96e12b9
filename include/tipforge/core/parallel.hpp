#pragma once
/// \file
/// One parallel loop for the whole code base: a fixed index range spread over a few threads, with
/// the first failing index's exception rethrown in the caller (docs/architecture.md, "Threads").

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace tipforge {

/// The number of threads to use for `requested` (0 means one per hardware thread, at least 1).
[[nodiscard]] inline unsigned resolve_thread_count(unsigned requested) {
  return requested > 0 ? requested : std::max(1U, std::thread::hardware_concurrency());
}

/// Runs body(i) for every i in [0, n) on up to `threads` threads (0: one per hardware thread);
/// the calling thread is one of them. Indices are handed out in increasing order.
///
/// Results are identical for every thread count when body(i) writes only outputs of its own
/// index and reads nothing another index writes (derive any random stream from i, not from the
/// thread). When bodies throw, no new index starts, the running ones finish, and the exception of
/// the smallest failing index is rethrown: the same one a serial loop would throw.
/// \throws whatever body throws
template <class Body>
void parallel_for(std::size_t n, unsigned threads, const Body& body) {
  const auto count = static_cast<unsigned>(std::min<std::size_t>(resolve_thread_count(threads), n));
  if (count <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  std::size_t failed_index = n;
  const auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (i < failed_index) failed_index = i, failure = std::current_exception();
        next.store(n);
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace tipforge
