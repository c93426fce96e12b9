#include "tipforge/core/mesh_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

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

/// Closed double cone: apex, a ring of n vertices and a bottom centre; the apex and the bottom
/// centre each have n faces. With `bowtie`, a second closed cone shares the apex (mirrored).
TriangleMesh cone_fan(int n, bool bowtie) {
  TriangleMesh m;
  const double pi = 3.14159265358979323846;
  auto add_cone = [&](double sign) {
    const int apex = 0;
    const int base = static_cast<int>(m.vertices.size());
    for (int i = 0; i < n; ++i) {
      const double a = 2 * pi * i / n;
      m.vertices.emplace_back(std::cos(a), std::sin(a), -sign);
    }
    const int bottom = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(0, 0, -sign);
    for (int i = 0; i < n; ++i) {
      const int a = base + i;
      const int b = base + (i + 1) % n;
      if (sign > 0) {
        m.faces.push_back({apex, a, b});
        m.faces.push_back({bottom, b, a});
      } else {
        m.faces.push_back({apex, b, a});
        m.faces.push_back({bottom, a, b});
      }
    }
  };
  m.vertices.emplace_back(0, 0, 0);
  add_cone(1.0);
  if (bowtie) add_cone(-1.0);
  return m;
}

// Issue 17: one vertex shared by 150,000 faces (the former check was quadratic in the valence).
TEST(MeshReport, HighValenceConeFanIsManifoldAndABowtieIsNot) {
  const MeshReport cone = report_mesh(cone_fan(150000, false));
  EXPECT_TRUE(cone.closed);
  EXPECT_TRUE(cone.manifold);
  EXPECT_TRUE(cone.consistently_oriented);
  EXPECT_EQ(cone.non_manifold_vertices, 0u);
  EXPECT_EQ(cone.components, 1u);

  const MeshReport bowtie = report_mesh(cone_fan(150000, true));
  EXPECT_TRUE(bowtie.closed);
  EXPECT_EQ(bowtie.non_manifold_edges, 0u);
  EXPECT_EQ(bowtie.non_manifold_vertices, 1u);  // the shared apex: two fans
  EXPECT_FALSE(bowtie.manifold);
}

/// Non-manifold vertices by the definition, pairwise (quadratic; small meshes only).
std::size_t brute_force_non_manifold_vertices(const TriangleMesh& mesh) {
  std::size_t bad = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    std::vector<std::size_t> around;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const auto& t = mesh.faces[f];
      if (t[0] == static_cast<int>(v) || t[1] == static_cast<int>(v) || t[2] == static_cast<int>(v))
        around.push_back(f);
    }
    if (around.size() < 2) continue;
    std::vector<std::size_t> group(around.size());
    std::iota(group.begin(), group.end(), 0);
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t a = 0; a < around.size(); ++a)
        for (std::size_t b = 0; b < around.size(); ++b) {
          bool share = false;
          for (const int x : mesh.faces[around[a]])
            for (const int y : mesh.faces[around[b]]) share = share || (x == y && x != static_cast<int>(v));
          if (share && group[b] > group[a]) {
            group[b] = group[a];
            changed = true;
          }
        }
    }
    for (const std::size_t g : group)
      if (g != group[0]) {
        ++bad;
        break;
      }
  }
  return bad;
}

TEST(MeshReport, NonManifoldVerticesMatchThePairwiseDefinition) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    TriangleMesh m;
    const int nv = 4 + static_cast<int>(rng() % 8);
    for (int i = 0; i < nv; ++i) m.vertices.emplace_back(i, i * i, 1);
    const int nf = 1 + static_cast<int>(rng() % 14);
    std::uniform_int_distribution<int> pick(0, nv - 1);
    for (int f = 0; f < nf; ++f) m.faces.push_back({pick(rng), pick(rng), pick(rng)});
    EXPECT_EQ(report_mesh(m).non_manifold_vertices, brute_force_non_manifold_vertices(m)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace tipforge
