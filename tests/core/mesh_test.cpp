#include "tipforge/core/mesh.hpp"

#include <gtest/gtest.h>

namespace tipforge {
namespace {

TriangleMesh unit_tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(Mesh, TetrahedronVolumeAndArea) {
  const TriangleMesh m = unit_tetrahedron();
  EXPECT_NEAR(signed_volume(m), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(surface_area(m), 1.5 + std::sqrt(3.0) / 2.0, 1e-12);
}

TEST(Mesh, MirrorKeepsVolumePositive) {
  TriangleMesh m = unit_tetrahedron();
  transform_mesh(m, Eigen::Vector3d(-1, 1, 1).asDiagonal(), Eigen::Vector3d(5, 0, 0));
  EXPECT_NEAR(signed_volume(m), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(bounding_box(m).min().x(), 4.0, 1e-12);
}

TEST(Mesh, AppendReindexes) {
  TriangleMesh a = unit_tetrahedron();
  append_mesh(a, unit_tetrahedron());
  EXPECT_EQ(a.vertices.size(), 8u);
  EXPECT_EQ(a.faces.back()[0], 5);
  EXPECT_NEAR(signed_volume(a), 2.0 / 6.0, 1e-12);
}

}  // namespace
}  // namespace tipforge
