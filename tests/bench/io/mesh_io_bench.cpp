// load_mesh on a finely tessellated sphere of 1,000,000 triangles written once as binary STL into a
// temporary folder; also the writers on the same mesh. Run: build/tests/bench/io/io_bench

#include "tipforge/io/mesh_io.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace {
namespace fs = std::filesystem;

/// UV sphere, radius 50 mm: 2 · segments · (rings − 1) triangles.
tipforge::TriangleMesh sphere(int rings, int segments) {
  tipforge::TriangleMesh mesh;
  const double pi = 3.14159265358979323846;
  const double r = 50.0;
  mesh.vertices.emplace_back(0, 0, r);
  for (int i = 1; i < rings; ++i) {
    const double theta = pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      mesh.vertices.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                                 r * std::cos(theta));
    }
  }
  mesh.vertices.emplace_back(0, 0, -r);
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) mesh.faces.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      mesh.faces.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      mesh.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < segments; ++j) mesh.faces.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  return mesh;
}

const tipforge::TriangleMesh& million() {
  static const tipforge::TriangleMesh mesh = sphere(501, 1000);  // 1,000,000 triangles
  return mesh;
}

fs::path temp_dir() {
  fs::path dir = fs::temp_directory_path() / ("tipforge-io-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

const fs::path& million_stl() {
  static const fs::path path = [] {
    fs::path p = temp_dir() / "sphere_1M.stl";
    tipforge::write_stl(p, million());
    return p;
  }();
  return path;
}

void load_binary_stl_1m(benchmark::State& state) {
  const fs::path& path = million_stl();
  std::size_t faces = 0;
  for (auto _ : state) {
    tipforge::MeshLoadResult result = tipforge::load_mesh(path, 1.0);
    faces = result.mesh.faces.size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["triangles"] = static_cast<double>(faces);
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
}
BENCHMARK(load_binary_stl_1m)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void write_stl_1m(benchmark::State& state) {
  const fs::path path = temp_dir() / "written.stl";
  for (auto _ : state) tipforge::write_stl(path, million());
}
BENCHMARK(write_stl_1m)->Unit(benchmark::kMillisecond);

void write_3mf_1m(benchmark::State& state) {
  const fs::path path = temp_dir() / "written.3mf";
  for (auto _ : state) tipforge::write_3mf(path, million());
}
BENCHMARK(write_3mf_1m)->Unit(benchmark::kMillisecond);

void load_3mf_1m(benchmark::State& state) {
  const fs::path path = temp_dir() / "read.3mf";
  tipforge::write_3mf(path, million());
  for (auto _ : state) benchmark::DoNotOptimize(tipforge::load_mesh(path, 1.0));
}
BENCHMARK(load_3mf_1m)->Unit(benchmark::kMillisecond);

/// Removes the temporary folder at exit.
struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("tipforge-io-bench-" + std::to_string(::getpid())), ec);
  }
} cleanup;

}  // namespace
