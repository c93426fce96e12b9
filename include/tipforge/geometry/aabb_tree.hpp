#pragma once
/// \file
/// Line casting and closest-point queries on a mesh through a CGAL AABB tree, built once per mesh.

#include "tipforge/core/mesh.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace tipforge {

/// Where a line or ray meets the mesh.
struct LineHit {
  double t = 0;  ///< line parameter: point = origin + t·direction (direction normalised)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< hit point, mm
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit outward normal of the hit face
  std::size_t face = 0;                              ///< index of the hit face
};

/// Closest surface point to a query.
struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< closest point on the surface, mm
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit outward normal of its face
  std::size_t face = 0;                              ///< face index
  double distance = 0;                               ///< |query − point|, mm
};

/// AABB tree over a mesh's triangles. Queries are const and thread-safe.
class AabbTree {
 public:
  /// Builds the tree over a copy of the mesh's triangles (mm, the mesh frame; queries use the same
  /// frame). Degenerate (zero-area) faces are left out: they have no normal.
  /// \throws InvalidInput when the mesh has no face of positive area, a vertex is not finite or a
  ///         face indexes a missing vertex
  explicit AabbTree(const TriangleMesh& mesh);
  ~AabbTree();
  AabbTree(AabbTree&& other) noexcept;
  AabbTree& operator=(AabbTree&& other) noexcept;
  AabbTree(const AabbTree&) = delete;
  AabbTree& operator=(const AabbTree&) = delete;

  /// Every intersection of the infinite line origin + t·direction with the mesh, sorted by t
  /// (t in mm along the normalised direction, negative behind the origin). Hits of one crossing on
  /// a shared edge or vertex (t within 1e-9·(mesh diagonal + |origin − mesh centre|)) are reported
  /// once, with the lowest face index. A line lying in a face's plane touches that face without
  /// crossing it and gets no hit from it (on a closed mesh its neighbours give the entry and exit).
  /// \pre |direction| > 0
  /// \throws InvalidInput when the origin or direction is not finite or the direction is zero
  [[nodiscard]] std::vector<LineHit> line_intersections(const Eigen::Vector3d& origin,
                                                        const Eigen::Vector3d& direction) const;
  /// First hit of the ray origin + t·direction, t > 0 (more exactly t above the merge tolerance of
  /// line_intersections(), so a ray cast from a surface point does not hit its own start).
  /// \pre |direction| > 0
  /// \throws InvalidInput when the origin or direction is not finite or the direction is zero
  [[nodiscard]] std::optional<LineHit> first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  /// Closest point of the surface to `query` (inside or outside the mesh).
  /// \throws InvalidInput when the query is not finite
  [[nodiscard]] ClosestPoint closest_point(const Eigen::Vector3d& query) const;
  /// Closest point of the surface to `query`, the search started from mesh face `hint_face` (any
  /// index; a face that is not in the tree is ignored). The distance is the one closest_point(query)
  /// finds; where several faces are equally close, which one is reported may differ. Much faster
  /// when the hint is near the answer, e.g. the face found for a nearby query (a pad point next to
  /// the last one, the same point slightly moved): nearer boxes are searched first and boxes farther
  /// than the best point so far are skipped.
  /// \throws InvalidInput when the query is not finite
  [[nodiscard]] ClosestPoint closest_point(const Eigen::Vector3d& query, std::size_t hint_face) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tipforge
