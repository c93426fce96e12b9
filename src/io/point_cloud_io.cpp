// load_point_cloud: PLY through tipforge's own reader (the contact areas tipforge writes itself,
// see ply_reader.cpp for why not assimp), other formats through assimp behind the same checks as
// load_mesh.

#include "tipforge/io/point_cloud_io.hpp"

#include "mesh_io_internal.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

PointCloud cloud_from_ply(const fs::path& path, double scale_to_mm) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading: " + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read failed");
  io_detail::PlyData ply = io_detail::parse_ply(path, bytes);
  PointCloud cloud;
  cloud.points = std::move(ply.positions);
  cloud.normals = std::move(ply.normals);
  for (std::size_t v = 0; v < cloud.points.size(); ++v) {
    if (!cloud.points[v].allFinite() || (!cloud.normals.empty() && !cloud.normals[v].allFinite())) {
      throw InvalidInput(path.string() + ": vertex " + std::to_string(v) +
                         " has a NaN or infinite coordinate or normal, expected finite numbers");
    }
    cloud.points[v] *= scale_to_mm;
  }
  return cloud;
}

PointCloud cloud_from_assimp(const fs::path& path, double scale_to_mm) {
  std::string head(16, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
  }
  io_detail::check_before_assimp(path, head, fs::file_size(path));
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
  if (!all_normals) cloud.normals.clear();
  return cloud;
}

}  // namespace

PointCloud load_point_cloud(const fs::path& path, double scale_to_mm) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw IoError(path.string() + ": file not found");
  if (fs::is_directory(status)) throw IoError(path.string() + ": is a folder, expected a point cloud file");
  if (!fs::is_regular_file(status)) {
    throw IoError(path.string() + ": is not a regular file (a pipe or device?), expected a point cloud file");
  }
  if (!(scale_to_mm > 0) || !std::isfinite(scale_to_mm)) {
    throw InvalidInput(path.string() + ": unit scale must be a positive number, got " + std::to_string(scale_to_mm));
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw IoError(path.string() + ": cannot read the file size: " + ec.message());
  if (size > max_mesh_file_bytes) {
    throw InvalidInput(path.string() + ": is " + std::to_string(size >> 20) + " MiB, more than the limit of " +
                       std::to_string(max_mesh_file_bytes >> 20) + " MiB for a point cloud file");
  }
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  PointCloud cloud = extension == ".ply" ? cloud_from_ply(path, scale_to_mm) : cloud_from_assimp(path, scale_to_mm);
  if (cloud.points.empty()) throw InvalidInput(path.string() + ": holds no vertex (expected a point cloud)");
  return cloud;
}

}  // namespace tipforge
