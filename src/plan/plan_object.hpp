#pragma once
// Private to the plan module: what PlanObject prepares once per object (the AABB tree, the
// collision grid, the sampled cloud P binned in a uniform grid) and the planner's access to it.

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/point_cloud.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/plan/collision.hpp"
#include "tipforge/plan/planner.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tipforge {

/// The cloud binned in a uniform grid, points stored cell by cell (index order within a cell).
struct CloudGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< corner of cell (0, 0, 0), mm
  double cell = 5.0;                                 ///< cell side, mm
  std::array<int, 3> n{1, 1, 1};                     ///< cells per axis
  std::vector<std::uint32_t> start;                  ///< first point of each cell (prefix sums), one past the end last
  std::vector<Eigen::Vector3d> points;               ///< the cloud's points, cell by cell
  std::vector<Eigen::Vector3d> normals;              ///< their normals

  /// Bins `cloud` with cells of about `cell_mm` (coarser when that would make more than 8e6 cells).
  void build(const PointCloud& cloud, double cell_mm);
  /// The cell index of coordinate v along axis a, clamped to the grid.
  [[nodiscard]] int axis_cell(double v, std::size_t a) const {
    const double f = std::floor((v - origin[static_cast<Eigen::Index>(a)]) / cell);
    return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(n[a] - 1)));
  }
  /// The flat index of the cell holding p.
  [[nodiscard]] std::size_t flat_cell(const Eigen::Vector3d& p) const {
    return (static_cast<std::size_t>(axis_cell(p.z(), 2)) * n[1] + axis_cell(p.y(), 1)) * n[0] + axis_cell(p.x(), 0);
  }
  /// Calls fn(point, normal) for every point within `radius` of `c`, in a fixed order.
  template <class F>
  void for_each_within(const Eigen::Vector3d& c, double radius, F&& fn) const {
    const double r2 = radius * radius;
    const int i0 = axis_cell(c.x() - radius, 0), i1 = axis_cell(c.x() + radius, 0);
    const int j0 = axis_cell(c.y() - radius, 1), j1 = axis_cell(c.y() + radius, 1);
    const int k0 = axis_cell(c.z() - radius, 2), k1 = axis_cell(c.z() + radius, 2);
    for (int k = k0; k <= k1; ++k) {
      for (int j = j0; j <= j1; ++j) {
        const std::size_t row = (static_cast<std::size_t>(k) * n[1] + j) * n[0];
        for (std::size_t s = start[row + i0]; s < start[row + i1 + 1]; ++s) {
          if ((points[s] - c).squaredNorm() <= r2) fn(points[s], normals[s]);
        }
      }
    }
  }
};

/// The search structures of a PlanObject.
struct PlanObject::Impl {
  std::string name;                                    ///< label
  TriangleMesh mesh;                                   ///< mm
  std::unique_ptr<AabbTree> tree;                      ///< line and closest-point queries
  std::unique_ptr<CollisionMesh> collision;            ///< box queries
  PointCloud cloud;                                    ///< P, with normals
  CloudGrid grid;                                      ///< P binned
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mean of P
  Eigen::AlignedBox3d box;                             ///< of the mesh
  bool closed = false;                                 ///< no boundary or non-manifold edge
  double sampling_mm = 1;                              ///< spacing of P
  double seconds = 0;                                  ///< preparation wall time
};

/// The planner's access to a PlanObject's structures (PlanObject's friend).
struct PlanObjectAccess {
  using Structures = PlanObject::Impl;  ///< the structures, by a name the planner may use
  /// The structures of `object`.
  static const Structures& of(const PlanObject& object) { return *object.impl_; }
};

}  // namespace tipforge
