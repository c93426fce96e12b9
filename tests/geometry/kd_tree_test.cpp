#include "tipforge/geometry/kd_tree.hpp"

#include "expect_error.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tipforge {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Eigen::Vector3d> pts(n);
  for (auto& p : pts) p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return pts;
}

/// Brute-force neighbours sorted by (squared distance, index).
std::vector<Neighbor> brute_sorted(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < pts.size(); ++i) all.push_back({i, (pts[i] - q).squaredNorm()});
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance || (a.squared_distance == b.squared_distance && a.index < b.index);
  });
  return all;
}

TEST(KdTree, NearestMatchesBruteForce) {
  const auto pts = random_points(2000, 7);
  const KdTree tree(pts);
  EXPECT_EQ(tree.size(), pts.size());
  const auto queries = random_points(300, 8);
  for (const auto& q : queries) {
    const auto expected = brute_sorted(pts, q).front();
    const Neighbor got = tree.nearest(q);
    EXPECT_EQ(got.index, expected.index);
    EXPECT_NEAR(got.squared_distance, expected.squared_distance, 1e-9);
  }
  // A query on a data point finds it at distance zero.
  EXPECT_EQ(tree.nearest(pts[123]).index, 123u);
  EXPECT_EQ(tree.nearest(pts[123]).squared_distance, 0.0);
}

TEST(KdTree, KNearestMatchesBruteForce) {
  const auto pts = random_points(1500, 11);
  const KdTree tree(pts);
  const auto queries = random_points(100, 12);
  for (const std::size_t k : {1u, 5u, 17u}) {
    for (const auto& q : queries) {
      const auto expected = brute_sorted(pts, q);
      const auto got = tree.k_nearest(q, k);
      ASSERT_EQ(got.size(), k);
      for (std::size_t i = 0; i < k; ++i) {
        EXPECT_EQ(got[i].index, expected[i].index);
        EXPECT_NEAR(got[i].squared_distance, expected[i].squared_distance, 1e-9);
      }
    }
  }
  // k larger than the set returns every point.
  const KdTree small(random_points(4, 3));
  EXPECT_EQ(small.k_nearest(Eigen::Vector3d::Zero(), 10).size(), 4u);
  EXPECT_TRUE(small.k_nearest(Eigen::Vector3d::Zero(), 0).empty());
}

TEST(KdTree, RadiusMatchesBruteForce) {
  const auto pts = random_points(3000, 21);
  const KdTree tree(pts);
  const auto queries = random_points(100, 22);
  for (const double r : {0.5, 2.0, 5.0}) {
    for (const auto& q : queries) {
      std::vector<Neighbor> expected;
      for (const auto& n : brute_sorted(pts, q)) {
        if (n.squared_distance <= r * r) expected.push_back(n);
      }
      const auto got = tree.within_radius(q, r);
      ASSERT_EQ(got.size(), expected.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].index, expected[i].index);
        if (i > 0) {
          EXPECT_LE(got[i - 1].squared_distance, got[i].squared_distance);
        }
      }
    }
  }
}

TEST(KdTree, TiesResolveToLowestIndexAndRadiusIsInclusive) {
  // Duplicates and points on a sphere of radius 1 around the origin.
  std::vector<Eigen::Vector3d> pts = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {1, 0, 0}, {3, 0, 0}};
  const KdTree tree(pts);
  EXPECT_EQ(tree.nearest(Eigen::Vector3d::Zero()).index, 0u);
  EXPECT_EQ(tree.nearest(Eigen::Vector3d(1, 0, 0)).index, 0u);
  const auto knn = tree.k_nearest(Eigen::Vector3d::Zero(), 3);
  ASSERT_EQ(knn.size(), 3u);
  EXPECT_EQ(knn[0].index, 0u);
  EXPECT_EQ(knn[1].index, 1u);
  EXPECT_EQ(knn[2].index, 2u);
  EXPECT_EQ(tree.within_radius(Eigen::Vector3d::Zero(), 1.0).size(), 5u);
  EXPECT_EQ(tree.within_radius(Eigen::Vector3d::Zero(), 0.999).size(), 0u);
}

TEST(KdTree, EmptyAndBadInput) {
  const KdTree empty(std::vector<Eigen::Vector3d>{});
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_THROW_NAMING((void)empty.nearest(Eigen::Vector3d::Zero()), InvalidInput, "KdTree::nearest", "holds no point");
  EXPECT_TRUE(empty.k_nearest(Eigen::Vector3d::Zero(), 3).empty());
  EXPECT_TRUE(empty.within_radius(Eigen::Vector3d::Zero(), 1.0).empty());

  EXPECT_THROW_NAMING(KdTree(std::vector<Eigen::Vector3d>{{0, 0, std::nan("")}}), InvalidInput,
                      "KdTree: point 0 is not finite");
  const KdTree tree(random_points(10, 1));
  EXPECT_THROW_NAMING((void)tree.within_radius(Eigen::Vector3d::Zero(), -1.0), InvalidInput, "KdTree::within_radius",
                      "radius");
  EXPECT_THROW_NAMING((void)tree.nearest(Eigen::Vector3d(std::nan(""), 0, 0)), InvalidInput, "KdTree::nearest",
                      "query point is not finite");
}

TEST(KdTree, MovedTreeStillAnswers) {
  const auto pts = random_points(500, 5);
  KdTree a(pts);
  KdTree b(std::move(a));
  EXPECT_EQ(b.nearest(pts[42]).index, 42u);
  KdTree c(random_points(3, 9));
  c = std::move(b);
  EXPECT_EQ(c.nearest(pts[7]).index, 7u);
  EXPECT_EQ(c.points().size(), pts.size());
}

}  // namespace
}  // namespace tipforge
