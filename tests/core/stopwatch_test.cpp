#include "tipforge/core/stopwatch.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace tipforge {
namespace {

// Only ordering properties: no timing thresholds (those belong in benchmarks).
TEST(Stopwatch, MonotoneAndRestartable) {
  Stopwatch watch;
  const double first = watch.seconds();
  EXPECT_GE(first, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const double second = watch.seconds();
  EXPECT_GT(second, first);
  watch.restart();
  EXPECT_LT(watch.seconds(), second);
}

}  // namespace
}  // namespace tipforge
