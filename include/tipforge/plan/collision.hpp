#pragma once
/// \file
/// Collision checks of convex gripper pieces (oriented boxes: fingers, knuckles, base, tip bodies)
/// against an object's triangles, with libccd (GJK for the intersection test, MPR for the depth),
/// pre-filtered by a uniform grid over the triangles built once per object.

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/rigid_transform.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <string>

namespace tipforge {

/// A box placed in the object frame: its local frame (centre at the origin, edges along the local
/// axes) → object frame, and half its extents, mm.
struct OrientedBox {
  std::string name;     ///< what it is, e.g. "finger 1: knuckle"
  RigidTransform pose;  ///< box frame → object frame; the box centre is pose.translation
  Eigen::Vector3d half_extents_mm = Eigen::Vector3d::Ones();  ///< > 0
};

/// Result of testing one box against the object.
struct BoxCollision {
  bool intersects = false;           ///< the box meets at least one triangle (touching counts)
  double depth_mm = 0;               ///< largest MPR penetration depth over the triangles it meets (when asked)
  std::size_t triangle = 0;          ///< a triangle it meets (the deepest when the depth was asked)
  std::size_t triangles_tested = 0;  ///< triangles that reached the exact (libccd) test
};

/// The object's triangles with a uniform-grid broad phase. Queries are const and thread-safe.
class CollisionMesh {
 public:
  /// Copies the triangles (mm) and bins them into a grid of about two triangles per cell (at most
  /// 2·10⁶ cells), coarser when long triangles would fill it past the grid_entries() budget.
  /// Degenerate faces are kept (they are still surface).
  /// \throws InvalidInput when the mesh has no face, a non-finite vertex or a face indexes a missing vertex
  explicit CollisionMesh(const TriangleMesh& mesh);
  ~CollisionMesh();
  CollisionMesh(CollisionMesh&& other) noexcept;
  CollisionMesh& operator=(CollisionMesh&& other) noexcept;
  CollisionMesh(const CollisionMesh&) = delete;
  CollisionMesh& operator=(const CollisionMesh&) = delete;

  /// Whether `box` meets a triangle: grid cells under the box's bounding box, a separating-axis
  /// rejection on the box's three face normals, then ccdGJKIntersect. With `want_depth`, every
  /// triangle met is also given to ccdMPRPenetration and the largest depth is reported; otherwise
  /// the test stops at the first triangle met. A box entirely inside a closed object meets no
  /// triangle: callers test containment separately (the planner does, with a ray).
  /// \throws InvalidInput for a box with a non-positive or non-finite extent
  [[nodiscard]] BoxCollision test(const OrientedBox& box, bool want_depth = false) const;

  /// Number of triangles.
  [[nodiscard]] std::size_t size() const;

  /// Triangle entries of the broad-phase grid (a triangle counts once per cell it is binned in):
  /// at most 16 per triangle plus 10⁶, whatever the triangles' shape or a vertex's valence.
  [[nodiscard]] std::size_t grid_entries() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tipforge
