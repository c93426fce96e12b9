#pragma once
// Private to the geometry module: Z-order (Morton) sorting of 3-D points for cache locality.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace tipforge::detail {

/// Spreads the 21 low bits of v to every third bit (for 63-bit Morton codes).
inline std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1FFFFFULL;
  v = (v | (v << 32U)) & 0x1F00000000FFFFULL;
  v = (v | (v << 16U)) & 0x1F0000FF0000FFULL;
  v = (v | (v << 8U)) & 0x100F00F00F00F00FULL;
  v = (v | (v << 4U)) & 0x10C30C30C30C30C3ULL;
  v = (v | (v << 2U)) & 0x1249249249249249ULL;
  return v;
}

/// Indices of `points` sorted along a Z-order curve over their bounding box (ties by index, so
/// the order is deterministic). Points close in space end up close in the order, which makes
/// spatial queries over the sorted points several times faster (fewer cache misses).
/// \pre every point is finite
inline std::vector<std::size_t> morton_order(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  const double extent = points.empty() ? 1.0 : std::max(box.sizes().maxCoeff(), 1e-300);
  const double to_cell = static_cast<double>((1U << 21U) - 1U) / extent;
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = (points[i] - box.min()) * to_cell;
    const auto cell = [&](int axis) { return static_cast<std::uint64_t>(std::clamp(q[axis], 0.0, 2097151.0)); };
    keyed[i] = {spread_bits(cell(0)) | (spread_bits(cell(1)) << 1U) | (spread_bits(cell(2)) << 2U), i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) order[i] = keyed[i].second;
  return order;
}

}  // namespace tipforge::detail
