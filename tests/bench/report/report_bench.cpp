// Report benchmarks (docs/benchmarks.md): rendering a mesh in three views, a surface height map,
// and the whole review page of the bundled Baxter example (after one design run).

#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/report/render.hpp"
#include "tipforge/report/report_page.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

namespace {

const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / "tipforge-report-bench";
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Three 320-pixel views of a sphere; range = edge length bound (smaller: more triangles).
void BM_MeshViews(benchmark::State& state) {
  const double edge = static_cast<double>(state.range(0)) / 10.0;
  const tipforge::TriangleMesh mesh = tipforge::make_sphere(30, 256, edge);
  for (auto _ : state) tipforge::write_mesh_views_png(work_dir() / "views.png", mesh);
  state.counters["triangles"] = static_cast<double>(mesh.faces.size());
}
BENCHMARK(BM_MeshViews)->Arg(20)->Arg(8)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_SurfaceHeightMap(benchmark::State& state) {
  tipforge::HeightMapOptions options;
  options.pixels_per_mm = static_cast<double>(state.range(0));
  for (auto _ : state) {
    tipforge::write_surface_height_map_png(
        work_dir() / "surface.png", [](double x, double y) { return 2 * std::sin(x / 3) * std::cos(y / 4); }, options);
  }
}
BENCHMARK(BM_SurfaceHeightMap)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

// The whole page (44 pictures, about 400 numbers) of the Baxter example.
void BM_WriteReport(benchmark::State& state) {
  const std::filesystem::path source = TIPFORGE_SOURCE_DIR;
  const auto dir = work_dir() / "baxter";
  if (!std::filesystem::exists(dir / "solids.json")) {
    tipforge::DesignStageOptions options;
    options.templates_dir = source / "templates";
    (void)tipforge::run_design(tipforge::load_job(source / "examples" / "baxter" / "job.yaml"), dir, options);
  }
  tipforge::ReportOptions options;
  options.templates_dir = source / "templates";
  for (auto _ : state) benchmark::DoNotOptimize(tipforge::write_report(dir, options));
}
BENCHMARK(BM_WriteReport)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
