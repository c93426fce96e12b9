#pragma once
/// \file
/// The one seeded uniform draw: portable across standard libraries (std distributions are
/// implementation-defined), so a seed gives the same numbers everywhere (docs/architecture.md,
/// "Seeds").

#include <cstdint>
#include <random>

namespace tipforge {

/// SplitMix64 finaliser of x + φ·2⁶⁴ (Steele et al. 2014): decorrelates seeds derived from a job
/// seed and a stream index, e.g. split_mix64(seed ^ split_mix64(chunk)).
[[nodiscard]] constexpr std::uint64_t split_mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// Uniform double in [0, 1) from the 53 high bits of one 64-bit draw of `rng`.
[[nodiscard]] inline double unit_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

/// A seeded stream of uniform doubles in [0, 1): std::mt19937_64 seeded with `seed`, each draw
/// unit_uniform of it.
class UniformDraw {
 public:
  /// The stream of generator seed `seed`.
  explicit UniformDraw(std::uint64_t seed) : engine_(seed) {}
  /// The next uniform double in [0, 1).
  double operator()() { return unit_uniform(engine_); }
  /// The underlying generator, for std algorithms that take one (e.g. std::shuffle).
  [[nodiscard]] std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace tipforge
