#include "tipforge/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace tipforge {
namespace {

TEST(UnitUniform, IsTheTop53BitsOfOneDraw) {
  std::mt19937_64 a(42);
  std::mt19937_64 b(42);
  for (int k = 0; k < 100; ++k) {
    const std::uint64_t raw = b();
    EXPECT_EQ(unit_uniform(a), static_cast<double>(raw >> 11U) / 9007199254740992.0);
  }
}

TEST(UnitUniform, MatchesTheStandardsCheckValue) {
  // std::mt19937_64's output is fixed by the standard (10000th draw of seed 5489 is
  // 9981545732273789042), so these values hold on every standard library.
  std::mt19937_64 rng;  // default seed 5489
  for (int k = 1; k < 10000; ++k) rng();
  EXPECT_EQ(rng(), 9981545732273789042ULL);
  std::mt19937_64 again;
  for (int k = 1; k < 10000; ++k) again();
  EXPECT_DOUBLE_EQ(unit_uniform(again), static_cast<double>(9981545732273789042ULL >> 11U) * 0x1.0p-53);
}

TEST(UniformDraw, InUnitIntervalWithMeanAndVarianceOfUniform) {
  UniformDraw draw(2018);
  const int n = 200000;
  double sum = 0;
  double sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double u = draw();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0 / 12.0, 0.002);
}

TEST(UniformDraw, SameSeedSameStreamOtherSeedOtherStream) {
  UniformDraw a(5);
  UniformDraw b(5);
  UniformDraw c(6);
  int differ = 0;
  for (int k = 0; k < 10; ++k) {
    const double x = a();
    EXPECT_EQ(x, b());
    differ += x != c() ? 1 : 0;
  }
  EXPECT_GT(differ, 8);
}

TEST(SplitMix64, MatchesTheReferenceSequence) {
  // Reference: the SplitMix64 generator of Steele et al. seeded with 0 starts 0xE220A8397B1DCDAF,
  // 0x6E789E6AA1B965F4 (state advanced by φ·2⁶⁴ each step).
  EXPECT_EQ(split_mix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(split_mix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
  EXPECT_NE(split_mix64(1), split_mix64(2));
}

}  // namespace
}  // namespace tipforge
