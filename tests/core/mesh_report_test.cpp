#include "tipforge/core/mesh_report.hpp"

#include <gtest/gtest.h>

namespace tipforge {
namespace {

TriangleMesh tetrahedron(const Eigen::Vector3d& offset) {
  TriangleMesh m;
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)})
    m.vertices.push_back(v + offset);
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(MeshReport, ClosedTetrahedron) {
  const MeshReport r = report_mesh(tetrahedron(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_edges, 0u);
  ASSERT_TRUE(r.volume_mm3.has_value());
  EXPECT_NEAR(*r.volume_mm3, 1.0 / 6.0, 1e-12);
}

TEST(MeshReport, OpenMeshHasBoundaryAndNoVolume) {
  TriangleMesh m = tetrahedron(Eigen::Vector3d::Zero());
  m.faces.pop_back();
  const MeshReport r = report_mesh(m);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_FALSE(r.volume_mm3.has_value());
}

TEST(MeshReport, FlippedFaceIsInconsistent) {
  TriangleMesh m = tetrahedron(Eigen::Vector3d::Zero());
  std::swap(m.faces[3][1], m.faces[3][2]);
  const MeshReport r = report_mesh(m);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_FALSE(r.volume_mm3.has_value());
}

TEST(MeshReport, TwoComponentsAndNonManifoldVertex) {
  TriangleMesh a = tetrahedron(Eigen::Vector3d::Zero());
  TriangleMesh b = tetrahedron(Eigen::Vector3d(3, 0, 0));
  append_mesh(a, b);
  EXPECT_EQ(report_mesh(a).components, 2u);
  EXPECT_TRUE(report_mesh(a).manifold);

  // Two tetrahedra touching at one vertex: closed edges, but the shared vertex has two fans.
  TriangleMesh c = tetrahedron(Eigen::Vector3d::Zero());
  TriangleMesh d = tetrahedron(Eigen::Vector3d(-1, 0, 0));  // vertex 1 of d coincides with vertex 0 of c
  const int offset = static_cast<int>(c.vertices.size());
  append_mesh(c, d);
  for (auto& f : c.faces)
    for (int& v : f)
      if (v == offset + 1) v = 0;
  const MeshReport r = report_mesh(c);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_FALSE(r.manifold);
  EXPECT_EQ(r.components, 2u);  // touching at a vertex only: two parts
}

TEST(MeshReport, NonManifoldEdge) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshReport r = report_mesh(m);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.closed);
}

}  // namespace
}  // namespace tipforge
