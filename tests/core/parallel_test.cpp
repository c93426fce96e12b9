#include "tipforge/core/parallel.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/random.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace tipforge {
namespace {

std::vector<double> draws(unsigned threads, std::size_t n) {
  std::vector<double> out(n);
  parallel_for(n, threads, [&](std::size_t i) {
    UniformDraw draw(split_mix64(7 ^ split_mix64(i)));
    double sum = 0;
    for (int k = 0; k < 100; ++k) sum += draw();
    out[i] = sum;
  });
  return out;
}

TEST(ParallelFor, VisitsEveryIndexOnce) {
  for (unsigned threads : {1U, 2U, 3U, 8U}) {
    std::vector<int> visits(1000, 0);
    parallel_for(visits.size(), threads, [&](std::size_t i) { ++visits[i]; });
    for (std::size_t i = 0; i < visits.size(); ++i) ASSERT_EQ(visits[i], 1) << "index " << i << ", " << threads;
  }
}

TEST(ParallelFor, ResultsDoNotDependOnTheThreadCount) {
  const std::vector<double> serial = draws(1, 257);
  EXPECT_EQ(draws(2, 257), serial);
  EXPECT_EQ(draws(5, 257), serial);
  EXPECT_EQ(draws(0, 257), serial);
}

TEST(ParallelFor, EmptyRangeRunsNothing) {
  bool ran = false;
  parallel_for(0, 4, [&](std::size_t) { ran = true; });
  EXPECT_FALSE(ran);
}

TEST(ParallelFor, RethrowsTheSmallestFailingIndexLikeASerialLoop) {
  for (unsigned threads : {1U, 2U, 4U}) {
    try {
      parallel_for(500, threads, [](std::size_t i) {
        if (i % 97 == 13) throw InvalidInput("index " + std::to_string(i));
      });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(std::string(e.what()), "index 13") << threads << " threads";
    }
  }
}

TEST(ParallelFor, StopsHandingOutIndicesAfterAFailure) {
  // Index 0 fails; every other index waits until it has failed and then takes 1 ms, so a loop that
  // kept handing out indices would run about 2,000 of them, while one that stops runs a few
  // (whatever the machine's load: no index can finish before the failure).
  constexpr std::size_t n = 2000;
  std::atomic<std::size_t> ran{0};
  std::atomic<bool> failed{false};
  EXPECT_THROW(parallel_for(n, 2,
                            [&](std::size_t i) {
                              ++ran;
                              if (i == 0) {
                                failed = true;
                                throw std::runtime_error("stop");
                              }
                              while (!failed) std::this_thread::yield();
                              std::this_thread::sleep_for(std::chrono::milliseconds(1));
                            }),
               std::runtime_error);
  EXPECT_LT(ran.load(), n / 2);
}

TEST(ResolveThreadCount, ZeroMeansHardwareAndAtLeastOne) {
  EXPECT_GE(resolve_thread_count(0), 1U);
  EXPECT_EQ(resolve_thread_count(3), 3U);
}

}  // namespace
}  // namespace tipforge
