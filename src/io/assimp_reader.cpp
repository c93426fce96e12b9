// Every format except STL goes through assimp: OBJ, PLY, OFF, glTF/GLB, 3MF (and whatever else the
// installed assimp reads). Scene-graph transforms are applied and all meshes merged into one soup;
// vertices are joined by position afterwards (finish_mesh), so OBJ seams split by normals or UVs close.

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace tipforge::io_detail {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return {};
  const auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}

// assimp only logs a missing material library (and we do not install its global logger), so the
// OBJ's `mtllib` lines are checked here. A missing .mtl is a warning: materials are not needed.
void check_material_libraries(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  std::ifstream in(path);
  std::string line;
  const std::filesystem::path folder = path.parent_path();
  while (std::getline(in, line)) {
    const std::string text = trim(line);
    if (text.rfind("mtllib", 0) != 0 || text.size() < 7 || std::isspace(static_cast<unsigned char>(text[6])) == 0)
      continue;
    const std::string names = trim(text.substr(6));
    std::error_code ec;
    if (names.empty() || std::filesystem::exists(folder / names, ec)) continue;
    std::istringstream list(names);
    std::string name;
    while (list >> name) {
      if (!std::filesystem::exists(folder / name, ec)) {
        warnings.push_back(prefix(path) + "missing material file " + name + " (materials ignored)");
      }
    }
  }
}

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
  if (lower_extension(path) == ".obj") check_material_libraries(path, soup.warnings);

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
