#include "tipforge/core/mesh_check.hpp"

#include "tipforge/core/errors.hpp"

namespace tipforge {

std::optional<MeshDefect> find_mesh_defect(const TriangleMesh& mesh, double coordinate_limit) {
  MeshDefect defect;
  defect.vertex_count = mesh.vertices.size();
  if (mesh.faces.empty()) return defect;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > coordinate_limit) {
      defect.kind = MeshDefect::Kind::bad_vertex;
      defect.vertex = v;
      return defect;
    }
  }
  const auto count = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const int index : mesh.faces[f]) {
      if (index < 0 || index >= count) {
        defect.kind = MeshDefect::Kind::missing_vertex;
        defect.face = f;
        defect.index = index;
        return defect;
      }
    }
  }
  return std::nullopt;
}

std::string describe(const MeshDefect& defect, const std::string& no_face_expected) {
  switch (defect.kind) {
    case MeshDefect::Kind::no_faces:
      return "the mesh has no face (expected " + no_face_expected + ")";
    case MeshDefect::Kind::bad_vertex:
      return "mesh vertex " + std::to_string(defect.vertex) + " is not finite (expected finite mm)";
    case MeshDefect::Kind::missing_vertex:
      return "face " + std::to_string(defect.face) + " has vertex index " + std::to_string(defect.index) +
             " (expected 0.." + std::to_string(static_cast<long long>(defect.vertex_count) - 1) + ")";
  }
  return "the mesh is not usable";
}

void require_usable_mesh(const TriangleMesh& mesh, const std::string& context, const std::string& no_face_expected) {
  if (const std::optional<MeshDefect> defect = find_mesh_defect(mesh)) {
    throw InvalidInput(context + ": " + describe(*defect, no_face_expected));
  }
}

}  // namespace tipforge
