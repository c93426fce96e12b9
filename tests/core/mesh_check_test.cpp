#include "tipforge/core/mesh_check.hpp"

#include "tipforge/core/errors.hpp"

#include "expect_error.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace tipforge {
namespace {

TriangleMesh triangle() {
  TriangleMesh m;
  m.vertices = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  m.faces = {{0, 1, 2}};
  return m;
}

TEST(FindMeshDefect, UsableMeshHasNone) {
  EXPECT_FALSE(find_mesh_defect(triangle()).has_value());
  EXPECT_NO_THROW(require_usable_mesh(triangle(), "test"));
}

TEST(FindMeshDefect, NoFaces) {
  TriangleMesh m = triangle();
  m.faces.clear();
  const auto defect = find_mesh_defect(m);
  ASSERT_TRUE(defect.has_value());
  EXPECT_EQ(defect->kind, MeshDefect::Kind::no_faces);
  EXPECT_THROW_NAMING(require_usable_mesh(m, "AabbTree"), InvalidInput,
                      "AabbTree: the mesh has no face (expected at least one triangle)");
  EXPECT_THROW_NAMING(require_usable_mesh(m, "sample_surface", "a surface to sample"), InvalidInput,
                      "sample_surface: the mesh has no face (expected a surface to sample)");
}

TEST(FindMeshDefect, LowestNonFiniteVertexFirst) {
  TriangleMesh m = triangle();
  m.vertices[2].y() = std::numeric_limits<double>::quiet_NaN();
  m.vertices[1].x() = std::numeric_limits<double>::infinity();
  m.faces[0][0] = 9;  // vertices are looked at before indices
  const auto defect = find_mesh_defect(m);
  ASSERT_TRUE(defect.has_value());
  EXPECT_EQ(defect->kind, MeshDefect::Kind::bad_vertex);
  EXPECT_EQ(defect->vertex, 1U);
  EXPECT_EQ(describe(*defect), "mesh vertex 1 is not finite (expected finite mm)");
}

TEST(FindMeshDefect, CoordinateLimit) {
  TriangleMesh m = triangle();
  m.vertices[2].z() = 1e300;
  EXPECT_FALSE(find_mesh_defect(m).has_value());
  const auto defect = find_mesh_defect(m, 1e38);
  ASSERT_TRUE(defect.has_value());
  EXPECT_EQ(defect->kind, MeshDefect::Kind::bad_vertex);
  EXPECT_EQ(defect->vertex, 2U);
}

TEST(FindMeshDefect, FirstOutOfRangeCorner) {
  TriangleMesh m = triangle();
  m.faces.push_back({0, -1, 3});
  m.faces.push_back({5, 1, 2});
  const auto defect = find_mesh_defect(m);
  ASSERT_TRUE(defect.has_value());
  EXPECT_EQ(defect->kind, MeshDefect::Kind::missing_vertex);
  EXPECT_EQ(defect->face, 1U);
  EXPECT_EQ(defect->index, -1);
  EXPECT_EQ(defect->vertex_count, 3U);
  EXPECT_THROW_NAMING(require_usable_mesh(m, "ctx"), InvalidInput, "ctx: face 1 has vertex index -1 (expected 0..2)");
}

}  // namespace
}  // namespace tipforge
