#pragma once
/// \file
/// Wall-clock timing of a stage or step (the `time_s` fields of the stage files).

#include <chrono>

namespace tipforge {

/// Starts on construction; seconds() reads the elapsed wall-clock time (steady clock).
class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  /// Seconds since construction or the last restart().
  [[nodiscard]] double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  /// Starts again from zero.
  void restart() { start_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace tipforge
