#pragma once
/// \file
/// Surface sampling: the object point cloud P of the paper (§III-A) from a mesh.

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/point_cloud.hpp"

#include <cstdint>

namespace tipforge {

/// Options of sample_surface().
struct SamplingOptions {
  /// Target spacing between neighbouring samples, mm. The sample count is ceil(area / spacing²).
  double spacing_mm = 0.5;
  /// Seed of the random generator; the same seed gives the same cloud on every machine.
  std::uint64_t seed = 1;
  /// Blue noise: draw `blue_noise_oversampling` times more uniform samples and thin them by
  /// weighted sample elimination (Yuksel 2015) to the target count. Slower, more even: the mean
  /// nearest-neighbour distance is ≈ 0.8·spacing and the smallest ≈ 0.65·spacing, against
  /// ≈ 0.5·spacing and ≈ 0 for uniform random samples.
  bool blue_noise = false;
  /// Oversampling factor for blue noise (≥ 1).
  double blue_noise_oversampling = 4.0;
  /// Worker threads; 0 = std::thread::hardware_concurrency(). The cloud does not depend on it.
  unsigned threads = 0;
};

/// Area-weighted random points on the surface with the face normal of each point: the object
/// cloud P of §III-A, in the mesh frame (mm). Each point picks a face with probability proportional
/// to its area, then a uniform point in it (√r₁ barycentric trick); its normal is the face's unit
/// outward normal. Exactly ceil(area / spacing_mm²) points are returned, in both modes.
/// Deterministic for a seed on every machine, independent of the thread count (fixed chunks of
/// samples, each with its own generator seeded from the seed and the chunk index).
/// \pre mesh has at least one face of positive area; options.spacing_mm > 0
/// \throws InvalidInput when the mesh has no area, a vertex is not finite, a face indexes a missing
///         vertex, the spacing is not positive and finite, the blue-noise oversampling is below 1,
///         or the spacing would draw more than 2·10⁸ samples
[[nodiscard]] PointCloud sample_surface(const TriangleMesh& mesh, const SamplingOptions& options = {});

}  // namespace tipforge
