// One verification plan as `tipforge plan` runs it: the object prepared (AABB tree, sampled cloud,
// grids), the designed pair and the flat baseline planned with the paper's L = 3, iter = 10, κ = 4,
// collisions checked, 2 threads. Objects: YCB meshes of ../shared/data (15,728 triangles, metres)
// and the mustard bottle subdivided three times (1,006,592 triangles). Tips: the bundled Baxter
// design (examples/baxter/job.yaml), generated once before timing.
// Targets (2 cores): 16k triangles ≤ 1 s wall; 1M triangles ≤ 10 s wall, peak memory ≤ 2 GB.

#include "tipforge/io/job.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/plan/gripper.hpp"
#include "tipforge/plan/planner.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace tipforge;

const fs::path source_dir = TIPFORGE_SOURCE_DIR;
const fs::path data_dir = TIPFORGE_SHARED_DATA_DIR;

struct Setup {
  MountTemplate mount;
  GripperModel gripper;
  Design design;
};

const Setup& setup() {
  static std::once_flag once;
  static std::unique_ptr<Setup> s;
  std::call_once(once, [] {
    s = std::make_unique<Setup>();
    const fs::path dir = fs::temp_directory_path() / "tipforge-plan-bench-design";
    fs::remove_all(dir);
    DesignStageOptions options;
    options.templates_dir = source_dir / "templates";
    (void)run_design(load_job(source_dir / "examples" / "baxter" / "job.yaml"), dir, options);
    s->design = load_design(dir / "design.json");
    s->mount = load_mount_template(source_dir / "templates" / "mounts" / "baxter_electric.yaml");
    s->gripper = load_gripper_model(source_dir / "templates" / "grippers" / "baxter_electric.yaml");
  });
  return *s;
}

PlanTip tip(const std::string& name) {
  const Setup& s = setup();
  if (name == "flat") return flat_plan_tip(s.design.pad, s.design.depth_mm, s.mount);
  const DesignedTip tip = find_tip(s.design, name);
  return plan_tip_from_printed_pad(name, printed_pad(tip, s.design), s.design.depth_mm, s.mount);
}

/// Each triangle split into four at its edge midpoints (shared midpoints, so the mesh stays closed).
TriangleMesh subdivide(const TriangleMesh& mesh) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  std::map<std::pair<int, int>, int> midpoint;
  const auto mid = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto found = midpoint.find(key);
    if (found != midpoint.end()) return found->second;
    out.vertices.push_back(0.5 *
                           (mesh.vertices[static_cast<std::size_t>(a)] + mesh.vertices[static_cast<std::size_t>(b)]));
    const int index = static_cast<int>(out.vertices.size() - 1);
    midpoint.emplace(key, index);
    return index;
  };
  for (const auto& f : mesh.faces) {
    const int ab = mid(f[0], f[1]);
    const int bc = mid(f[1], f[2]);
    const int ca = mid(f[2], f[0]);
    out.faces.push_back({f[0], ab, ca});
    out.faces.push_back({ab, f[1], bc});
    out.faces.push_back({ca, bc, f[2]});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
}

/// object name, subdivisions, slot, pair
void plan_one(benchmark::State& state, const std::string& object, int subdivisions, int slot,
              const std::array<std::string, 2>& pair) {
  const fs::path file = data_dir / "objects" / (object + ".obj");
  if (!fs::is_regular_file(file)) {
    state.SkipWithError("../shared/data is absent: YCB objects not available");
    return;
  }
  TriangleMesh mesh = load_mesh(file, 1000.0).mesh;
  for (int k = 0; k < subdivisions; ++k) mesh = subdivide(mesh);
  const PlanTip a = tip(pair[0]);
  const PlanTip b = tip(pair[1]);
  const PlanTip flat = tip("flat");
  const GripperSetup gripper{setup().gripper, GripperConfiguration{slot, "narrow"}};
  PlanOptions options;
  options.threads = 2;
  PlanObjectOptions object_options;
  object_options.threads = 2;
  GraspPlan designed;
  GraspPlan baseline;
  double prepare = 0;
  for (auto _ : state) {
    const PlanObject prepared(mesh, object, object_options);
    prepare = prepared.preparation_seconds();
    designed = plan_grasp(prepared, a, b, &gripper, options);
    baseline = plan_grasp(prepared, flat, flat, &gripper, options);
    benchmark::DoNotOptimize(designed.feasible);
  }
  if (!designed.feasible) state.SetLabel(designed.reason);
  state.counters["triangles"] = static_cast<double>(mesh.faces.size());
  state.counters["prepare_s"] = prepare;
  state.counters["pair_s"] = designed.diagnostics.timings.total_s;
  state.counters["flat_s"] = baseline.diagnostics.timings.total_s;
  state.counters["feasible"] = designed.feasible ? 1 : 0;
  state.counters["cost_mm2"] = designed.cost_mm2;
  state.counters["flat_cost_mm2"] = baseline.cost_mm2;
  state.counters["evaluations"] =
      static_cast<double>(designed.diagnostics.evaluations + baseline.diagnostics.evaluations);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void gelatin_box_16k(benchmark::State& state) {
  plan_one(state, "YcbGelatinBox", 0, 2, {"I", "II"});
}
void mustard_bottle_16k(benchmark::State& state) {
  plan_one(state, "YcbMustardBottle", 0, 3, {"II", "III"});
}
void power_drill_16k(benchmark::State& state) {
  plan_one(state, "YcbPowerDrill", 0, 3, {"I", "II"});
}
void mustard_bottle_1m(benchmark::State& state) {
  plan_one(state, "YcbMustardBottle", 3, 3, {"II", "III"});
}

}  // namespace

BENCHMARK(gelatin_box_16k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(mustard_bottle_16k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(power_drill_16k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(mustard_bottle_1m)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
