// Every format except STL and OBJ goes through assimp: PLY, OFF, glTF/GLB, 3MF (and whatever else
// the installed assimp reads). Scene-graph transforms are applied and all meshes merged into one
// soup; vertices are joined by position afterwards (finish_mesh), since assimp may split a file's
// vertices by normal or UV, or make one per face corner.

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <filesystem>
#include <string>

namespace tipforge::io_detail {
namespace {

void append_triangles(const std::filesystem::path& path, const aiScene& scene, TriangleSoup& soup) {
  std::size_t skipped = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {  // points and lines survive triangulation
        ++skipped;
        continue;
      }
      for (unsigned k = 0; k < 3; ++k) {
        const unsigned index = face.mIndices[k];
        if (index >= mesh.mNumVertices) {
          throw InvalidInput(prefix(path) + "face " + std::to_string(f) + " of mesh " + std::to_string(m) +
                             " refers to vertex " + std::to_string(index) + " but the mesh has " +
                             std::to_string(mesh.mNumVertices) + " vertices");
        }
        const aiVector3D& v = mesh.mVertices[index];
        soup.xyz.push_back(static_cast<float>(v.x));
        soup.xyz.push_back(static_cast<float>(v.y));
        soup.xyz.push_back(static_cast<float>(v.z));
      }
    }
  }
  if (skipped > 0) {
    soup.warnings.push_back(prefix(path) + "ignored " + std::to_string(skipped) + " point or line primitives");
  }
}

}  // namespace

TriangleSoup read_with_assimp(const std::filesystem::path& path) {
  TriangleSoup soup;
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path.string(), flags);
  if (scene == nullptr) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unknown error";
    throw InvalidInput(prefix(path) +
                       "not a mesh file that can be read (expected STL, OBJ, PLY, OFF, glTF/GLB or 3MF): " + reason);
  }
  append_triangles(path, *scene, soup);
  return soup;
}

}  // namespace tipforge::io_detail
