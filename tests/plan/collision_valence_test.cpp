// Issue 17: the collision broad phase on a mesh whose triangles all meet at one vertex (a closed
// cone fan of 150,000 faces around the apex), which made the grid hold 2·10⁹ entries (8.3 GB).

#include "tipforge/plan/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tipforge {
namespace {

/// Closed cone: apex (0, 0, h), a ring of n vertices of radius r at z = 0, a bottom centre.
TriangleMesh cone_fan(int n, double r, double h) {
  TriangleMesh m;
  const double pi = 3.14159265358979323846;
  m.vertices.emplace_back(0, 0, h);
  for (int i = 0; i < n; ++i) m.vertices.emplace_back(r * std::cos(2 * pi * i / n), r * std::sin(2 * pi * i / n), 0);
  m.vertices.emplace_back(0, 0, 0);
  const int bottom = n + 1;
  for (int i = 0; i < n; ++i) {
    const int a = 1 + i;
    const int b = 1 + (i + 1) % n;
    m.faces.push_back({0, a, b});
    m.faces.push_back({bottom, b, a});
  }
  return m;
}

OrientedBox box_at(const Eigen::Vector3d& centre, double half) {
  OrientedBox box;
  box.name = "probe";
  box.pose.translation = centre;
  box.half_extents_mm = Eigen::Vector3d::Constant(half);
  return box;
}

TEST(CollisionValence, ConeFanGridStaysLinearAndAnswersStayRight) {
  const TriangleMesh cone = cone_fan(150000, 30.0, 40.0);
  const CollisionMesh mesh(cone);
  EXPECT_EQ(mesh.size(), cone.faces.size());
  EXPECT_LE(static_cast<double>(mesh.grid_entries()), 16.0 * static_cast<double>(mesh.size()) + 1e6);
  EXPECT_GE(mesh.grid_entries(), mesh.size());  // every triangle is binned somewhere

  EXPECT_TRUE(mesh.test(box_at({0, 0, 40}, 0.5)).intersects);          // around the apex
  EXPECT_TRUE(mesh.test(box_at({30, 0, 0}, 0.5)).intersects);          // on the rim
  EXPECT_FALSE(mesh.test(box_at({0, 0, 45}, 1.0)).intersects);         // above the apex
  EXPECT_FALSE(mesh.test(box_at({25, 25, 30}, 1.0)).intersects);       // outside the side
  EXPECT_FALSE(mesh.test(box_at({0, 0, 15}, 2.0)).intersects);         // inside, touching nothing
  const BoxCollision deep = mesh.test(box_at({0, 0, 38}, 3.0), true);  // the apex pokes into it
  EXPECT_TRUE(deep.intersects);
  EXPECT_GT(deep.depth_mm, 0.0);
}

}  // namespace
}  // namespace tipforge
