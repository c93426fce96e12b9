#include "tipforge/io/point_cloud_io.hpp"

#include "tipforge/core/errors.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cmath>
#include <system_error>

namespace tipforge {

PointCloud load_point_cloud(const std::filesystem::path& path, double scale_to_mm) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path.string() + ": is a folder, expected a point cloud file");
  if (!(scale_to_mm > 0) || !std::isfinite(scale_to_mm)) {
    throw InvalidInput(path.string() + ": unit scale must be a positive number, got " + std::to_string(scale_to_mm));
  }
  Assimp::Importer importer;
  // Points only: no post-processing that would drop or merge vertices.
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  if (scene == nullptr) {
    throw InvalidInput(path.string() + ": not a readable point cloud (" + importer.GetErrorString() + ")");
  }
  PointCloud cloud;
  bool all_normals = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    all_normals = all_normals && mesh->HasNormals();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      Eigen::Vector3d point(p.x, p.y, p.z);
      if (!point.allFinite()) {
        throw InvalidInput(path.string() + ": vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
      }
      cloud.points.push_back(point * scale_to_mm);
      if (mesh->HasNormals()) {
        const aiVector3D& n = mesh->mNormals[v];
        cloud.normals.emplace_back(n.x, n.y, n.z);
      }
    }
  }
  if (cloud.points.empty()) throw InvalidInput(path.string() + ": holds no vertex (expected a point cloud)");
  if (!all_normals) cloud.normals.clear();
  return cloud;
}

}  // namespace tipforge
