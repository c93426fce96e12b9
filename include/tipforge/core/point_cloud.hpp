#pragma once
/// \file
/// Point cloud with unit normals: the sampled object surface P of the paper (§III-A).

#include <Eigen/Core>

#include <vector>

namespace tipforge {

/// Points (mm) with one unit outward normal each; `normals` is empty or as long as `points`.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;   ///< positions, mm
  std::vector<Eigen::Vector3d> normals;  ///< unit outward normals, same order as points

  /// Number of points.
  [[nodiscard]] std::size_t size() const { return points.size(); }
  /// True when the cloud holds no point.
  [[nodiscard]] bool empty() const { return points.empty(); }
};

}  // namespace tipforge
