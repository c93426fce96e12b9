// Geometry benchmarks. Run: build-<name>/tests/bench/geometry/geometry_bench
// Inputs are spheres of radius 20 mm built in code: icospheres (geometry_test_meshes.hpp), level 5 =
// 20,480 faces and level 8 = 1,310,720 faces, and a latitude-longitude sphere of 998,000 faces.
#include "geometry_test_meshes.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/geometry/kd_tree.hpp"
#include "tipforge/geometry/sampling.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace tipforge {
namespace {

constexpr double kRadius = 20.0;

/// Latitude-longitude sphere: `rings` bands of `segments` quads (two triangles each; one at the poles).
TriangleMesh make_uv_sphere(double radius, int rings, int segments) {
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, radius);
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      m.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                              radius * std::cos(theta));
    }
  }
  m.vertices.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      m.faces.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.faces.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  }
  for (int s = 0; s < segments; ++s) m.faces.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  return m;
}

/// Level 5 or 8 icosphere; level 0 = the 998,000-face latitude-longitude sphere.
const TriangleMesh& sphere(int level) {
  static const TriangleMesh level5 = testing::make_icosphere(kRadius, 5);
  static const TriangleMesh level8 = testing::make_icosphere(kRadius, 8);
  static const TriangleMesh uv = make_uv_sphere(kRadius, 500, 1000);
  return level == 5 ? level5 : level == 8 ? level8 : uv;
}

/// Spacing giving `count` samples on `mesh`.
double spacing_for(const TriangleMesh& mesh, double count) {
  return std::sqrt(surface_area(mesh) / count) * (1.0 + 1e-9);
}

/// Seeded lines through the sphere: origin outside, direction towards a random inner point.
struct Line {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
};
std::vector<Line> random_lines(std::size_t n) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  std::vector<Line> lines(n);
  for (auto& l : lines) {
    const Eigen::Vector3d from = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized() * 2.0 * kRadius;
    const Eigen::Vector3d to = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)) * 0.4 * kRadius;
    l = {from, to - from};
  }
  return lines;
}

/// 1,000,000 uniform samples; arg 0 = icosphere level (face count of the area table), arg 1 = threads.
void BM_SampleUniform1M(benchmark::State& state) {
  const TriangleMesh& mesh = sphere(static_cast<int>(state.range(0)));
  SamplingOptions options;
  options.spacing_mm = spacing_for(mesh, 1e6);
  options.threads = static_cast<unsigned>(state.range(1));
  std::size_t n = 0;
  for (auto _ : state) {
    const PointCloud cloud = sample_surface(mesh, options);
    n = cloud.size();
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["points"] = static_cast<double>(n);
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
}
BENCHMARK(BM_SampleUniform1M)->Args({5, 0})->Args({5, 1})->Args({8, 0})->Unit(benchmark::kMillisecond);

/// 100,000 blue-noise samples (400,000 drawn and eliminated).
void BM_SampleBlueNoise100k(benchmark::State& state) {
  const TriangleMesh& mesh = sphere(5);
  SamplingOptions options;
  options.spacing_mm = spacing_for(mesh, 1e5);
  options.blue_noise = true;
  for (auto _ : state) benchmark::DoNotOptimize(sample_surface(mesh, options).points.data());
}
BENCHMARK(BM_SampleBlueNoise100k)->Unit(benchmark::kMillisecond);

/// AABB tree build; arg = mesh (0: 998,000 faces, 8: 1,310,720 faces).
void BM_AabbBuild(benchmark::State& state) {
  const TriangleMesh& mesh = sphere(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const AabbTree tree(mesh);
    benchmark::DoNotOptimize(&tree);
  }
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
}
BENCHMARK(BM_AabbBuild)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond);

/// 100,000 lines with all hits (tree built outside the timing); arg = mesh as BM_AabbBuild.
void BM_AabbCast100kLines(benchmark::State& state) {
  const AabbTree tree(sphere(static_cast<int>(state.range(0))));
  const auto lines = random_lines(100000);
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (const Line& l : lines) hits += tree.line_intersections(l.origin, l.direction).size();
  }
  state.counters["hits"] = static_cast<double>(hits);
}
BENCHMARK(BM_AabbCast100kLines)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond);

/// The target as one figure: build + 100,000 lines with all hits; arg = mesh as BM_AabbBuild.
void BM_AabbBuildAndCast(benchmark::State& state) {
  const auto lines = random_lines(100000);
  for (auto _ : state) {
    const AabbTree tree(sphere(static_cast<int>(state.range(0))));
    std::size_t hits = 0;
    for (const Line& l : lines) hits += tree.line_intersections(l.origin, l.direction).size();
    benchmark::DoNotOptimize(hits);
  }
}
BENCHMARK(BM_AabbBuildAndCast)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(2);

/// 100,000 first hits of rays on 998,000 triangles.
void BM_AabbFirstHit100k(benchmark::State& state) {
  const AabbTree tree(sphere(0));
  const auto lines = random_lines(100000);
  for (auto _ : state) {
    double sum = 0;
    for (const Line& l : lines) {
      if (const auto h = tree.first_hit(l.origin, l.direction)) sum += h->t;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_AabbFirstHit100k)->Unit(benchmark::kMillisecond);

/// 100,000 closest points on 998,000 triangles, queries within ±2 mm of the surface. (Queries
/// deep inside a sphere are the worst case of any bounding-volume tree: every box is near.)
void BM_AabbClosest100k(benchmark::State& state) {
  const AabbTree tree(sphere(0));
  std::mt19937_64 rng(6);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> offset(-2.0, 2.0);
  std::vector<Eigen::Vector3d> queries(100000);
  for (auto& q : queries)
    q = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized() * (kRadius + offset(rng));
  (void)tree.closest_point(Eigen::Vector3d::Zero());  // builds CGAL's distance-query kd-tree
  for (auto _ : state) {
    double sum = 0;
    for (const auto& q : queries) sum += tree.closest_point(q).distance;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_AabbClosest100k)->Unit(benchmark::kMillisecond);

/// k-d tree on 1,000,000 points: build, then 100,000 nearest and 100,000 radius queries.
void BM_KdTree1M(benchmark::State& state) {
  SamplingOptions options;
  options.spacing_mm = spacing_for(sphere(5), 1e6);
  const PointCloud cloud = sample_surface(sphere(5), options);
  const auto lines = random_lines(100000);
  for (auto _ : state) {
    const KdTree tree(cloud.points);
    std::size_t found = 0;
    for (const Line& l : lines) {
      const Eigen::Vector3d q = l.origin.normalized() * kRadius;
      found += tree.nearest(q).index & 1U;
      found += tree.within_radius(q, 3.0 * options.spacing_mm).size();
    }
    benchmark::DoNotOptimize(found);
  }
}
BENCHMARK(BM_KdTree1M)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tipforge
