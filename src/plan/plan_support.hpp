#pragma once
// Private to the plan module: the small helpers its files share (thread pool, seeded draw, number
// text, wall clock).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace tipforge::plan_detail {

constexpr double pi = 3.14159265358979323846;                    ///< π
constexpr double inf = std::numeric_limits<double>::infinity();  ///< +∞

using Clock = std::chrono::steady_clock;

/// Seconds since `start`.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// `v` with `precision` significant digits, for messages.
inline std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

/// `requested`, or every core for 0.
inline unsigned thread_count(unsigned requested) {
  return requested == 0 ? std::max(1U, std::thread::hardware_concurrency()) : requested;
}

/// Runs fn(i) for i in [0, n) on up to `threads` threads; rethrows the first exception.
template <class F>
void parallel_for(std::size_t n, unsigned threads, F&& fn) {
  if (threads <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    try {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= n) return;
        fn(i);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(n);
    }
  };
  std::vector<std::thread> pool;
  const auto count = static_cast<unsigned>(std::min<std::size_t>(threads, n));
  pool.reserve(count - 1);
  for (unsigned k = 1; k < count; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// Portable uniform double in [0, 1) from a 64-bit generator (std distributions differ between
/// standard libraries).
inline double unit_random(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

}  // namespace tipforge::plan_detail
