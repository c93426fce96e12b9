#pragma once
// Helpers of the solid tests: the Baxter template, cubes, and slicing a mesh by a plane z = const.

#include "test_support.hpp"
#include "tipforge/core/mesh.hpp"
#include "tipforge/solid/mount.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace tipforge::testing {

inline MountTemplate baxter_mount() {
  return load_mount_template(source_dir() / "templates/mounts/baxter_electric.yaml");
}

/// Axis-aligned closed outward cube of edge `size` centred at `centre`.
inline TriangleMesh cube(const Eigen::Vector3d& centre, double size) {
  TriangleMesh m;
  const double h = size / 2;
  for (int k = 0; k < 8; ++k) {
    m.vertices.push_back(centre + Eigen::Vector3d((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h));
  }
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

using Segment2 = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

/// The segments where the plane z = `z` cuts the mesh's triangles, as (x, y) pairs.
inline std::vector<Segment2> slice(const TriangleMesh& mesh, double z) {
  std::vector<Segment2> segments;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    std::vector<Eigen::Vector2d> points;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = mesh.corner(f, k);
      const Eigen::Vector3d& b = mesh.corner(f, (k + 1) % 3);
      if ((a.z() - z) * (b.z() - z) < 0) {
        const double t = (z - a.z()) / (b.z() - a.z());
        points.emplace_back(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()));
      }
    }
    if (points.size() == 2) segments.emplace_back(points[0], points[1]);
  }
  return segments;
}

/// Inside intervals of the slice along the line y = `y` (even-odd rule), sorted.
inline std::vector<std::pair<double, double>> intervals_at_y(const std::vector<Segment2>& segments, double y) {
  std::vector<double> xs;
  for (const auto& [a, b] : segments) {
    if ((a.y() > y) != (b.y() > y)) xs.push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
  }
  std::sort(xs.begin(), xs.end());
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2) out.emplace_back(xs[i], xs[i + 1]);
  return out;
}

/// Inside intervals of the slice along the line x = `x`.
inline std::vector<std::pair<double, double>> intervals_at_x(const std::vector<Segment2>& segments, double x) {
  std::vector<Segment2> swapped;
  for (const auto& [a, b] : segments)
    swapped.emplace_back(Eigen::Vector2d(a.y(), a.x()), Eigen::Vector2d(b.y(), b.x()));
  return intervals_at_y(swapped, x);
}

/// All segment end points of a slice.
inline std::vector<Eigen::Vector2d> slice_points(const std::vector<Segment2>& segments) {
  std::vector<Eigen::Vector2d> points;
  for (const auto& [a, b] : segments) points.push_back(a), points.push_back(b);
  return points;
}

/// Even-odd point-in-polygon test.
inline bool inside_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x())) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace tipforge::testing
