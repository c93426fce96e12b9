#include "tipforge/geometry/sampling.hpp"

#include "expect_error.hpp"
#include "geometry_test_meshes.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/kd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tipforge {
namespace {

using testing::make_box;
using testing::make_icosphere;

std::size_t expected_count(const TriangleMesh& mesh, double spacing) {
  return static_cast<std::size_t>(std::ceil(surface_area(mesh) / (spacing * spacing)));
}

struct NearestStats {
  double mean = 0;
  double min = 0;
};

/// Mean and minimum distance from each sample to its nearest other sample.
NearestStats nearest_stats(const PointCloud& cloud) {
  const KdTree tree(cloud.points);
  NearestStats s;
  s.min = std::numeric_limits<double>::infinity();
  for (const auto& p : cloud.points) {
    const auto two = tree.k_nearest(p, 2);
    const double d = std::sqrt(two.at(1).squared_distance);
    s.mean += d;
    s.min = std::min(s.min, d);
  }
  s.mean /= static_cast<double>(cloud.size());
  return s;
}

/// Largest distance from seeded random probe points on the box surface to the nearest sample.
double largest_gap_on_box(const PointCloud& cloud, const TriangleMesh& box) {
  const KdTree tree(cloud.points);
  SamplingOptions probes;
  probes.spacing_mm = 1.0;
  probes.seed = 999;
  double gap = 0;
  for (const auto& p : sample_surface(box, probes).points)
    gap = std::max(gap, std::sqrt(tree.nearest(p).squared_distance));
  return gap;
}

/// Index 0..5 of the box side a point lies on (-x, +x, -y, +y, -z, +z), or -1 when on none.
int box_side(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double eps = 1e-12;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(p[axis] - lo[axis]) < eps) return 2 * axis;
    if (std::abs(p[axis] - hi[axis]) < eps) return 2 * axis + 1;
  }
  return -1;
}

TEST(Sampling, BoxCountSurfaceNormalsAndAreaProportion) {
  const Eigen::Vector3d lo(0, 0, 0);
  const Eigen::Vector3d hi(20, 30, 40);
  const TriangleMesh box = make_box(lo, hi);  // area 5200 mm²
  SamplingOptions options;
  options.spacing_mm = 0.5;
  const PointCloud cloud = sample_surface(box, options);
  ASSERT_EQ(cloud.size(), expected_count(box, 0.5));
  ASSERT_EQ(cloud.normals.size(), cloud.size());

  std::array<double, 6> hits{};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    const int side = box_side(p, lo, hi);
    ASSERT_GE(side, 0) << "point " << i << " is off the surface";
    EXPECT_TRUE((p.array() >= lo.array() - 1e-12).all() && (p.array() <= hi.array() + 1e-12).all());
    Eigen::Vector3d outward = Eigen::Vector3d::Zero();
    outward[side / 2] = (side % 2) ? 1.0 : -1.0;
    // The face normal equals the side's outward axis (points on an edge may belong to either side).
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0, 1e-12);
    if (box_side(p, lo, hi) == side && cloud.normals[i].dot(outward) > 0.5) {
      EXPECT_TRUE(cloud.normals[i].isApprox(outward, 1e-12));
    }
    hits[static_cast<std::size_t>(side)] += 1;
  }
  // Each side gets points in proportion to its area (binomial, 5 sigma).
  const double n = static_cast<double>(cloud.size());
  const std::array<double, 3> side_area = {30.0 * 40.0, 20.0 * 40.0, 20.0 * 30.0};
  for (int side = 0; side < 6; ++side) {
    const double q = side_area[static_cast<std::size_t>(side / 2)] / surface_area(box);
    EXPECT_NEAR(hits[static_cast<std::size_t>(side)] / n, q, 5.0 * std::sqrt(q * (1 - q) / n)) << "side " << side;
  }
}

TEST(Sampling, SpherePointsOnSurfaceWithOutwardNormals) {
  const double radius = 10.0;
  const Eigen::Vector3d center(3, -1, 2);
  const TriangleMesh sphere = make_icosphere(radius, 4, center);
  SamplingOptions options;
  options.spacing_mm = 0.4;
  const PointCloud cloud = sample_surface(sphere, options);
  ASSERT_EQ(cloud.size(), expected_count(sphere, 0.4));
  // Facets of a level-4 icosphere lie within ≈ 0.03 mm inside the sphere.
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d r = cloud.points[i] - center;
    EXPECT_LE(r.norm(), radius + 1e-9);
    EXPECT_GE(r.norm(), radius - 0.05);
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0, 1e-12);
    EXPECT_GT(cloud.normals[i].dot(r.normalized()), 0.99);
  }
}

TEST(Sampling, UniformNearestNeighbourDistanceMatchesPoissonProcess) {
  // For a uniform random (Poisson) process of density 1/s², the mean nearest-neighbour distance is s/2.
  const TriangleMesh sphere = make_icosphere(10.0, 4);
  SamplingOptions options;
  options.spacing_mm = 0.5;
  const NearestStats s = nearest_stats(sample_surface(sphere, options));
  EXPECT_GT(s.mean, 0.45 * options.spacing_mm);
  EXPECT_LT(s.mean, 0.55 * options.spacing_mm);
}

TEST(Sampling, BlueNoiseIsMoreEvenThanUniform) {
  const TriangleMesh box = make_box({0, 0, 0}, {20, 30, 40});
  SamplingOptions uniform;
  uniform.spacing_mm = 1.0;
  SamplingOptions blue = uniform;
  blue.blue_noise = true;
  const PointCloud u = sample_surface(box, uniform);
  const PointCloud b = sample_surface(box, blue);
  ASSERT_EQ(b.size(), expected_count(box, 1.0));
  ASSERT_EQ(b.normals.size(), b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_GE(box_side(b.points[i], {0, 0, 0}, {20, 30, 40}), 0);
    EXPECT_NEAR(b.normals[i].norm(), 1.0, 1e-12);
  }
  const NearestStats su = nearest_stats(u);
  const NearestStats sb = nearest_stats(b);
  EXPECT_GT(sb.mean, 0.7 * blue.spacing_mm);
  EXPECT_LT(sb.mean, 1.0 * blue.spacing_mm);
  EXPECT_GT(sb.min, 0.5 * blue.spacing_mm);
  EXPECT_GT(sb.min, 10.0 * su.min);
  // Coverage: no large hole (uniform random clouds have holes of ≈ 2 spacings).
  EXPECT_LT(largest_gap_on_box(b, box), 1.3 * blue.spacing_mm);
  EXPECT_LT(largest_gap_on_box(b, box), largest_gap_on_box(u, box));
}

TEST(Sampling, BlueNoiseOnSphere) {
  const TriangleMesh sphere = make_icosphere(10.0, 4);
  SamplingOptions blue;
  blue.spacing_mm = 0.8;
  blue.blue_noise = true;
  const PointCloud b = sample_surface(sphere, blue);
  ASSERT_EQ(b.size(), expected_count(sphere, 0.8));
  const NearestStats sb = nearest_stats(b);
  EXPECT_GT(sb.mean, 0.7 * blue.spacing_mm);
  EXPECT_GT(sb.min, 0.5 * blue.spacing_mm);
}

TEST(Sampling, DeterministicForSeedAndThreadCount) {
  const TriangleMesh sphere = make_icosphere(10.0, 3);
  for (const bool blue : {false, true}) {
    SamplingOptions a;
    a.spacing_mm = blue ? 0.35 : 0.1;  // several chunks of samples: ≈ 41000 drawn, ≈ 125000 drawn
    a.blue_noise = blue;
    a.threads = 1;
    SamplingOptions b = a;
    b.threads = 3;
    SamplingOptions c = a;
    c.seed = 2;
    const PointCloud pa = sample_surface(sphere, a);
    const PointCloud pb = sample_surface(sphere, b);
    const PointCloud pc = sample_surface(sphere, c);
    ASSERT_EQ(pa.size(), pb.size());
    EXPECT_EQ(pa.points, pb.points);
    EXPECT_EQ(pa.normals, pb.normals);
    EXPECT_EQ(pa.points, sample_surface(sphere, a).points);
    ASSERT_EQ(pa.size(), pc.size());
    EXPECT_NE(pa.points, pc.points);
  }
}

TEST(Sampling, DegenerateFacesAreNeverSampled) {
  TriangleMesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  mesh.vertices.emplace_back(5, 5, 5);
  mesh.faces.insert(mesh.faces.begin(), {0, 1, 1});  // zero area, first
  mesh.faces.push_back({8, 8, 8});                   // zero area, last
  SamplingOptions options;
  options.spacing_mm = 0.05;
  const PointCloud cloud = sample_surface(mesh, options);
  EXPECT_EQ(cloud.size(), expected_count(mesh, 0.05));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_LE(cloud.points[i].maxCoeff(), 1.0 + 1e-12);
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0, 1e-12);
  }
}

TEST(Sampling, BadInputThrowsInvalidInput) {
  const TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  SamplingOptions options;
  options.spacing_mm = 0.0;
  EXPECT_THROW_NAMING((void)sample_surface(box, options), InvalidInput, "sample_surface", "spacing_mm");
  options.spacing_mm = std::nan("");
  EXPECT_THROW_NAMING((void)sample_surface(box, options), InvalidInput, "sample_surface", "spacing_mm");
  options.spacing_mm = 1e-6;  // 6e12 points
  EXPECT_THROW_NAMING((void)sample_surface(box, options), InvalidInput, "sample_surface", "spacing_mm");
  options.spacing_mm = 0.5;
  options.blue_noise = true;
  options.blue_noise_oversampling = 0.5;
  EXPECT_THROW_NAMING((void)sample_surface(box, options), InvalidInput, "sample_surface", "blue_noise_oversampling");

  EXPECT_THROW_NAMING((void)sample_surface(TriangleMesh{}), InvalidInput, "sample_surface: the mesh has no face");
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.faces = {{0, 1, 2}};
  EXPECT_THROW_NAMING((void)sample_surface(flat), InvalidInput, "sample_surface: the mesh has no area");
  TriangleMesh bad_index = box;
  bad_index.faces[0][2] = -1;
  EXPECT_THROW_NAMING((void)sample_surface(bad_index), InvalidInput, "sample_surface: face 0 has vertex index -1");
}

}  // namespace
}  // namespace tipforge
