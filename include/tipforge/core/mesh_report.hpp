#pragma once
/// \file
/// Topology and size report of a triangle mesh (`tipforge inspect`).

#include "tipforge/core/mesh.hpp"

#include <cstddef>
#include <optional>

namespace tipforge {

/// What `tipforge inspect` says about a mesh. Edges are undirected vertex pairs.
struct MeshReport {
  std::size_t vertices = 0;                            ///< vertex count
  std::size_t triangles = 0;                           ///< face count
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();  ///< mm
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();  ///< mm
  std::size_t boundary_edges = 0;                      ///< edges with exactly one incident face
  std::size_t non_manifold_edges = 0;                  ///< edges with three or more incident faces
  std::size_t non_manifold_vertices = 0;               ///< vertices whose incident faces form more than one fan
  std::size_t components = 0;                          ///< connected components: faces joined through shared edges
  bool closed = false;                                 ///< no boundary edge and no non-manifold edge
  bool manifold = false;                               ///< every edge has ≤ 2 faces and every vertex one fan
  bool consistently_oriented = false;                  ///< every interior edge is used once in each direction
  std::optional<double> volume_mm3;                    ///< signed volume when closed and consistently oriented
  std::optional<double> area_mm2;                      ///< surface area, always set for a non-empty mesh
};

/// Computes the report in O(F log F), whatever the vertex valences (no per-vertex pairwise test).
[[nodiscard]] MeshReport report_mesh(const TriangleMesh& mesh);

}  // namespace tipforge
