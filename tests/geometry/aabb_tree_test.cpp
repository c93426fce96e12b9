#include "tipforge/geometry/aabb_tree.hpp"

#include "expect_error.hpp"
#include "geometry_test_meshes.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

namespace tipforge {
namespace {

using testing::make_box;
using testing::make_icosphere;

TEST(AabbTree, TestMeshesAreClosedAndOutward) {
  EXPECT_NEAR(signed_volume(make_box({0, 0, 0}, {2, 3, 4})), 24.0, 1e-12);
  EXPECT_GT(signed_volume(make_icosphere(10.0, 3)), 0.0);
}

TEST(AabbTree, BoxLineCrossingIsExact) {
  const AabbTree tree(make_box({0, 0, 0}, {2, 3, 4}));
  // Direction is normalised internally: t is in mm.
  const auto hits = tree.line_intersections({-5, 1.3, 1.7}, {3, 0, 0});
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 5.0, 1e-12);
  EXPECT_NEAR(hits[1].t, 7.0, 1e-12);
  EXPECT_TRUE(hits[0].point.isApprox(Eigen::Vector3d(0, 1.3, 1.7), 1e-12));
  EXPECT_TRUE(hits[1].point.isApprox(Eigen::Vector3d(2, 1.3, 1.7), 1e-12));
  EXPECT_TRUE(hits[0].normal.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  EXPECT_TRUE(hits[1].normal.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));

  // The infinite line reports hits behind the origin too (negative t), sorted.
  const auto behind = tree.line_intersections({1, 1, 10}, {0, 0, 1});
  ASSERT_EQ(behind.size(), 2u);
  EXPECT_NEAR(behind[0].t, -10.0, 1e-12);
  EXPECT_NEAR(behind[1].t, -6.0, 1e-12);
  EXPECT_TRUE(behind[0].normal.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(behind[1].normal.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
}

TEST(AabbTree, LineThroughSharedEdgeIsReportedOnce) {
  // Bottom and top faces are split along the diagonal from (0,0) to (2,3): a vertical line
  // through a point of that diagonal crosses two triangles at once on each face.
  const AabbTree tree(make_box({0, 0, 0}, {2, 3, 4}));
  const auto hits = tree.line_intersections({1.0, 1.5, -1.0}, {0, 0, 1});
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 1.0, 1e-9);
  EXPECT_NEAR(hits[1].t, 5.0, 1e-9);
  EXPECT_TRUE(hits[0].normal.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(hits[1].normal.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));

  // A line along the cube diagonal enters and leaves through vertices shared by 5-6 triangles.
  const AabbTree cube(make_box({0, 0, 0}, {2, 2, 2}));
  const auto corner = cube.line_intersections({-1, -1, -1}, {1, 1, 1});
  ASSERT_EQ(corner.size(), 2u);
  EXPECT_NEAR(corner[0].t, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(corner[1].t, 3.0 * std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(corner[0].point.norm(), 0.0, 1e-9);
  EXPECT_NEAR((corner[1].point - Eigen::Vector3d(2, 2, 2)).norm(), 0.0, 1e-9);
}

TEST(AabbTree, LineInAFacePlaneEntersAndLeavesThroughItsNeighbours) {
  // The line lies in the bottom face z = 0: it touches those triangles without crossing them;
  // it enters and leaves through the edges of the side faces x = 0 and x = 2.
  const AabbTree tree(make_box({0, 0, 0}, {2, 3, 4}));
  const auto hits = tree.line_intersections({-1, 1.3, 0}, {1, 0, 0});
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 1.0, 1e-9);
  EXPECT_NEAR(hits[1].t, 3.0, 1e-9);
}

TEST(AabbTree, FaceIndicesSurviveSkippedDegenerateFaces) {
  TriangleMesh mesh = make_box({0, 0, 0}, {2, 3, 4});
  mesh.faces.insert(mesh.faces.begin() + 3, {0, 0, 1});  // zero area, skipped by the tree
  mesh.faces.insert(mesh.faces.begin(), {1, 1, 1});
  const AabbTree tree(mesh);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.1, 1.9);
  for (int i = 0; i < 50; ++i) {
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)}) {
      const Eigen::Vector3d origin = Eigen::Vector3d(u(rng), u(rng), u(rng)) - 10.0 * d;
      for (const LineHit& h : tree.line_intersections(origin, d)) {
        ASSERT_LT(h.face, mesh.faces.size());
        EXPECT_TRUE(face_normal(mesh, h.face).isApprox(h.normal, 1e-12));
        EXPECT_NEAR(face_normal(mesh, h.face).dot(h.point - mesh.corner(h.face, 0)), 0.0, 1e-9);
      }
    }
  }
  const ClosestPoint c = tree.closest_point({1, 1, 9});
  EXPECT_TRUE(face_normal(mesh, c.face).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  // Hints name mesh faces: a skipped face is no hint, a kept one starts the search.
  for (std::size_t hint = 0; hint <= mesh.faces.size(); ++hint) {
    const ClosestPoint h = tree.closest_point({1, 1, 9}, hint);
    EXPECT_EQ(h.face, c.face) << hint;
    EXPECT_EQ(h.distance, c.distance) << hint;
  }
}

TEST(AabbTree, MissesGiveNothing) {
  const AabbTree tree(make_box({0, 0, 0}, {2, 3, 4}));
  EXPECT_TRUE(tree.line_intersections({-5, 3.5, 1}, {1, 0, 0}).empty());
  EXPECT_TRUE(tree.line_intersections({-5, -5, -5}, {1, -1, 0}).empty());
  EXPECT_FALSE(tree.first_hit({-5, 3.5, 1}, {1, 0, 0}).has_value());
  // The line would hit, but the ray points away.
  EXPECT_FALSE(tree.first_hit({-5, 1, 1}, {-1, 0, 0}).has_value());
}

TEST(AabbTree, FirstHitOfRay) {
  const AabbTree tree(make_box({0, 0, 0}, {2, 3, 4}));
  const auto from_outside = tree.first_hit({-5, 1, 1}, {2, 0, 0});
  ASSERT_TRUE(from_outside.has_value());
  EXPECT_NEAR(from_outside->t, 5.0, 1e-12);
  EXPECT_TRUE(from_outside->normal.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));

  const auto from_inside = tree.first_hit({1, 1, 1}, {0, 1, 0});
  ASSERT_TRUE(from_inside.has_value());
  EXPECT_NEAR(from_inside->t, 2.0, 1e-12);
  EXPECT_TRUE(from_inside->normal.isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));

  // A ray cast from a surface point does not hit its own start (t > 0).
  const auto from_surface = tree.first_hit({0, 1, 1}, {1, 0, 0});
  ASSERT_TRUE(from_surface.has_value());
  EXPECT_NEAR(from_surface->t, 2.0, 1e-12);
  EXPECT_GT(from_surface->t, 0.0);
}

TEST(AabbTree, ClosestPointOnBox) {
  const AabbTree tree(make_box({0, 0, 0}, {2, 3, 4}));
  const ClosestPoint above = tree.closest_point({1, 1, 7});
  EXPECT_NEAR(above.distance, 3.0, 1e-12);
  EXPECT_TRUE(above.point.isApprox(Eigen::Vector3d(1, 1, 4), 1e-12));
  EXPECT_TRUE(above.normal.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));

  const ClosestPoint inside = tree.closest_point({1.9, 1.5, 2});
  EXPECT_NEAR(inside.distance, 0.1, 1e-12);
  EXPECT_TRUE(inside.normal.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));

  const ClosestPoint off_corner = tree.closest_point({3, 4, 5});
  EXPECT_NEAR(off_corner.distance, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR((off_corner.point - Eigen::Vector3d(2, 3, 4)).norm(), 0.0, 1e-12);
}

TEST(AabbTree, SphereLinesMatchAnalyticAnswer) {
  const double radius = 10.0;
  const Eigen::Vector3d center(1, -2, 3);
  const AabbTree tree(make_icosphere(radius, 5, center));  // 20480 faces, edge ≈ 0.34 mm
  // Chord sagitta of the facets is ≈ 1.5 µm; t errors grow for grazing lines (offset ≤ 0.9 R).
  const double tol = 0.01;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3d d(gauss(rng), gauss(rng), gauss(rng));
    d.normalize();
    Eigen::Vector3d side = d.unitOrthogonal();
    side = Eigen::AngleAxisd(2 * M_PI * unit(rng), d) * side;
    const double offset = 0.9 * radius * std::sqrt(unit(rng));
    const double along = 30.0 * (unit(rng) - 0.5);
    const Eigen::Vector3d origin = center + offset * side - along * d;
    const double half_chord = std::sqrt(radius * radius - offset * offset);

    const auto hits = tree.line_intersections(origin, 2.5 * d);
    ASSERT_EQ(hits.size(), 2u) << "line " << i;
    EXPECT_NEAR(hits[0].t, along - half_chord, tol);
    EXPECT_NEAR(hits[1].t, along + half_chord, tol);
    for (const LineHit& h : hits) {
      EXPECT_NEAR((h.point - center).norm(), radius, tol);
      EXPECT_NEAR((origin + h.t * d - h.point).norm(), 0.0, 1e-9);
      EXPECT_NEAR(h.normal.norm(), 1.0, 1e-12);
      EXPECT_GT(h.normal.dot((h.point - center).normalized()), 0.999);
    }
    const auto first = tree.first_hit(origin, d);
    if (along - half_chord > 0) {
      ASSERT_TRUE(first.has_value());
      EXPECT_NEAR(first->t, hits[0].t, 1e-9);
    } else if (along + half_chord > 0) {
      ASSERT_TRUE(first.has_value());
      EXPECT_NEAR(first->t, hits[1].t, 1e-9);
    } else {
      EXPECT_FALSE(first.has_value());
    }
  }
  // A miss beside the sphere.
  EXPECT_TRUE(tree.line_intersections(center + Eigen::Vector3d(0, 0, 1.01 * radius), {1, 0, 0}).empty());
}

TEST(AabbTree, LineThroughIcosphereVertexIsReportedOnce) {
  // (0, 1, φ) is an icosahedron vertex shared by five triangles, and so is its antipode.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const AabbTree tree(make_icosphere(5.0, 2));
  const Eigen::Vector3d d = Eigen::Vector3d(0, 1, phi).normalized();
  const auto hits = tree.line_intersections(-20.0 * d, d);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 15.0, 1e-9);
  EXPECT_NEAR(hits[1].t, 25.0, 1e-9);
}

TEST(AabbTree, ClosestPointOnSphere) {
  const double radius = 10.0;
  const AabbTree tree(make_icosphere(radius, 4));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    if (q.norm() < 1.0) continue;
    const ClosestPoint c = tree.closest_point(q);
    EXPECT_NEAR(c.distance, std::abs(q.norm() - radius), 0.02);
    EXPECT_NEAR(c.distance, (q - c.point).norm(), 1e-12);
    EXPECT_GT(c.normal.dot(q.normalized()), 0.99);
  }
}

TEST(AabbTree, HintedClosestPointFindsTheSameDistanceFromAnyHint) {
  // A fine sphere (no ties) and a box (ties on its edges and corners); hints: the answer's face,
  // a random face, the farthest face and indices that are no face at all.
  for (const TriangleMesh& mesh : {make_icosphere(10.0, 4), make_box({0, 0, 0}, {2, 3, 4})}) {
    const AabbTree tree(mesh);
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-15.0, 15.0);
    std::uniform_int_distribution<std::size_t> face(0, mesh.faces.size() - 1);
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d q(u(rng), u(rng), u(rng));
      const ClosestPoint plain = tree.closest_point(q);
      for (const std::size_t hint : {plain.face, face(rng), std::size_t{0}, mesh.faces.size(), std::size_t(-1)}) {
        const ClosestPoint hinted = tree.closest_point(q, hint);
        ASSERT_EQ(hinted.distance, plain.distance) << q.transpose() << " hint " << hint;
        EXPECT_NEAR((hinted.point - q).norm(), hinted.distance, 1e-12);
        EXPECT_TRUE(face_normal(mesh, hinted.face).isApprox(hinted.normal, 1e-12));
        // The reported face holds the point.
        EXPECT_NEAR(face_normal(mesh, hinted.face).dot(hinted.point - mesh.corner(hinted.face, 0)), 0.0, 1e-9);
      }
    }
  }
}

TEST(AabbTree, ConcurrentQueriesAgree) {
  const AabbTree tree(make_icosphere(10.0, 4));
  std::vector<Eigen::Vector3d> queries;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  for (int i = 0; i < 400; ++i) queries.emplace_back(u(rng), u(rng), u(rng));
  std::vector<double> a(queries.size());
  std::vector<double> b(queries.size());
  auto run = [&](std::vector<double>& out) {
    for (std::size_t i = 0; i < queries.size(); ++i) {
      out[i] = tree.closest_point(queries[i]).distance + 1e3 * tree.line_intersections(queries[i], {0, 0, 1}).size();
    }
  };
  std::thread t1(run, std::ref(a));
  std::thread t2(run, std::ref(b));
  t1.join();
  t2.join();
  EXPECT_EQ(a, b);
}

TEST(AabbTree, BadInputThrowsInvalidInput) {
  EXPECT_THROW_NAMING(AabbTree(TriangleMesh{}), InvalidInput, "AabbTree: the mesh has no face");
  TriangleMesh bad_index = make_box({0, 0, 0}, {1, 1, 1});
  bad_index.faces[3][1] = 99;
  EXPECT_THROW_NAMING(AabbTree{bad_index}, InvalidInput, "AabbTree: face", "has vertex index");
  TriangleMesh degenerate;
  degenerate.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  degenerate.faces = {{0, 1, 2}};
  EXPECT_THROW_NAMING(AabbTree{degenerate}, InvalidInput, "AabbTree: every face of the mesh is degenerate");

  const AabbTree tree(make_box({0, 0, 0}, {1, 1, 1}));
  EXPECT_THROW_NAMING((void)tree.line_intersections({0, 0, 0}, {0, 0, 0}), InvalidInput, "AabbTree::line_intersections",
                      "direction");
  EXPECT_THROW_NAMING((void)tree.first_hit({std::nan(""), 0, 0}, {1, 0, 0}), InvalidInput, "AabbTree::first_hit",
                      "origin is not finite");
  EXPECT_THROW_NAMING((void)tree.closest_point({std::nan(""), 0, 0}), InvalidInput, "AabbTree::closest_point",
                      "query point is not finite");
}

TEST(AabbTree, MovedTreeStillAnswers) {
  AabbTree a(make_box({0, 0, 0}, {2, 3, 4}));
  AabbTree b(std::move(a));
  EXPECT_EQ(b.line_intersections({-1, 1, 1}, {1, 0, 0}).size(), 2u);
}

}  // namespace
}  // namespace tipforge
