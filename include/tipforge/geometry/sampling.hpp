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
  /// weighted sample elimination (Yuksel 2015) to the target count. Slower, more even.
  bool blue_noise = false;
  /// Oversampling factor for blue noise (≥ 1).
  double blue_noise_oversampling = 4.0;
};

/// Area-weighted random points on the surface with the face normal of each point.
/// Deterministic for a seed, independent of thread count.
/// \pre mesh has at least one face of positive area; options.spacing_mm > 0
/// \throws InvalidInput when the mesh has no area or the spacing is not positive
[[nodiscard]] PointCloud sample_surface(const TriangleMesh& mesh, const SamplingOptions& options = {});

}  // namespace tipforge
