#pragma once
/// \file
/// The one check that a TriangleMesh is usable at all (faces present, coordinates finite, indices
/// in range), done before any algorithm trusts it. Topology (closed, 2-manifold, oriented) is
/// report_mesh's job (mesh_report.hpp).

#include "tipforge/core/mesh.hpp"

#include <cstddef>
#include <limits>
#include <optional>
#include <string>

namespace tipforge {

/// The first thing wrong with a mesh, in the order find_mesh_defect looks.
struct MeshDefect {
  /// What is wrong.
  enum class Kind {
    no_faces,        ///< the mesh has no triangle
    bad_vertex,      ///< vertex `vertex` has a NaN, infinite or too large coordinate
    missing_vertex,  ///< face `face` uses index `index`, outside 0 … vertex_count − 1
  };
  Kind kind = Kind::no_faces;    ///< what is wrong
  std::size_t vertex = 0;        ///< the bad vertex (bad_vertex)
  std::size_t face = 0;          ///< the face (missing_vertex)
  long long index = 0;           ///< its out-of-range vertex index (missing_vertex)
  std::size_t vertex_count = 0;  ///< vertices in the mesh
};

/// The first defect of `mesh`, or nothing when it is usable: no faces, else the lowest vertex with
/// a coordinate that is not finite or exceeds `coordinate_limit` in magnitude (mm), else the first
/// corner (face order, then corner order) whose index is out of range. O(V + F).
[[nodiscard]] std::optional<MeshDefect> find_mesh_defect(
    const TriangleMesh& mesh, double coordinate_limit = std::numeric_limits<double>::infinity());

/// The defect in words, without a prefix: "the mesh has no face (expected <no_face_expected>)",
/// "mesh vertex 3 is not finite (expected finite mm)", "face 2 has vertex index 7 (expected 0..5)".
[[nodiscard]] std::string describe(const MeshDefect& defect,
                                   const std::string& no_face_expected = "at least one triangle");

/// Throws when find_mesh_defect finds a defect (with an infinite coordinate limit).
/// \param context the prefix of the message, e.g. "AabbTree" or a file name
/// \param no_face_expected what an empty mesh lacks, e.g. "a surface to sample"
/// \throws InvalidInput "<context>: " + describe(defect, no_face_expected)
void require_usable_mesh(const TriangleMesh& mesh, const std::string& context,
                         const std::string& no_face_expected = "at least one triangle");

}  // namespace tipforge
