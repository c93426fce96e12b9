// `tipforge design … --plate` and `tipforge solid DIR --gcode` end to end: the plate holds every
// written tip twice, in print orientation, apart, named and in mm; plate.json says what is on it;
// without prusa-slicer the run still succeeds and says why there is no G-code; with a slicer on
// PATH (here a stand-in that checks its arguments, so the wiring is tested without a minute of
// slicing; plate_test.cpp slices with the real one) the summary and plate.json carry its figures.

#include "cli_run.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <map>
#include <regex>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

using RunResult = testing::CliRun;
using testing::shell_quoted;

/// Runs `tipforge <arguments>` in `dir` with PATH set to `path` (so prusa-slicer is found or not).
RunResult run(const fs::path& dir, const std::string& path, const std::string& arguments) {
  return testing::run_in(dir, TIPFORGE_EXECUTABLE, arguments, "PATH=" + shell_quoted(path));
}

/// The written tips (tip_<name>.stl in `dir`) by name, in the tip frame T.
std::map<std::string, TriangleMesh> written_tips(const fs::path& dir) {
  std::map<std::string, TriangleMesh> tips;
  static const std::regex stl(R"(tip_(.+)\.stl)");
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, stl)) tips[m[1].str()] = load_mesh(e.path()).mesh;
  }
  return tips;
}

/// Checks plate.json against the tips: two parts per tip, named, on the bed, 6 mm apart, each as
/// tall as the tip's extent along `up_axis` of T; and plate.3mf holds twice the tips' volume.
void expect_plate_of(const fs::path& dir, const std::string& orientation, int up_axis) {
  const std::map<std::string, TriangleMesh> tips = written_tips(dir);
  ASSERT_EQ(tips.size(), 4u) << "three designed tips and flat";
  const nlohmann::json plate = nlohmann::json::parse(read_file(dir / "plate.json"));
  EXPECT_EQ(plate["schema"], "tipforge.plate/1");
  EXPECT_EQ(plate["unit"], "millimeter");
  EXPECT_EQ(plate["orientation"], orientation);
  ASSERT_EQ(plate["parts"].size(), 2 * tips.size());
  std::vector<Eigen::AlignedBox2d> footprints;
  double volume = 0;
  for (const auto& tip : tips) {
    const std::string& name = tip.first;
    const TriangleMesh& mesh = tip.second;
    const double height = bounding_box(mesh).sizes()(up_axis);
    volume += 2 * signed_volume(mesh);
    for (const std::string copy : {" #1", " #2"}) {
      const auto part = std::find_if(plate["parts"].begin(), plate["parts"].end(),
                                     [&](const nlohmann::json& p) { return p["name"] == "tip_" + name + copy; });
      ASSERT_NE(part, plate["parts"].end()) << "tip_" << name << copy;
      const Eigen::Vector3d min((*part)["min_mm"][0], (*part)["min_mm"][1], (*part)["min_mm"][2]);
      const Eigen::Vector3d max((*part)["max_mm"][0], (*part)["max_mm"][1], (*part)["max_mm"][2]);
      EXPECT_NEAR(min.z(), 0.0, 1e-6) << name;
      EXPECT_NEAR(max.z() - min.z(), height, 1e-3) << name << copy;
      EXPECT_GE(min.x(), 0.0);
      EXPECT_GE(min.y(), 0.0);
      EXPECT_LE(max.x(), 250.0);
      EXPECT_LE(max.y(), 210.0);
      footprints.emplace_back(min.head<2>(), max.head<2>());
    }
  }
  for (std::size_t a = 0; a < footprints.size(); ++a) {
    for (std::size_t b = a + 1; b < footprints.size(); ++b) {
      EXPECT_GE(footprints[a].exteriorDistance(footprints[b]), 6.0 - 1e-6) << a << " " << b;
    }
  }
  const MeshLoadResult read = load_mesh(dir / "plate.3mf");
  EXPECT_NEAR(signed_volume(read.mesh), volume, 1e-3 * volume);
  EXPECT_TRUE(read.warnings.empty());
}

TEST(PlateCli, DesignWritesThePlateAndSaysWhyThereIsNoGcodeWithoutTheSlicer) {
  const fs::path dir = testing::fresh_temp_dir();
  fs::create_directories(dir / "no-slicer");  // PATH without prusa-slicer
  const std::string job = (testing::source_dir() / "examples" / "baxter" / "job.yaml").string();
  const RunResult design = run(dir, (dir / "no-slicer").string(), "design " + shell_quoted(job) + " --out d --gcode");
  ASSERT_EQ(design.exit_code, 0) << design.err;
  EXPECT_NE(design.out.find("print plate"), std::string::npos) << design.out;
  EXPECT_NE(design.out.find("8 parts, pad up"), std::string::npos) << design.out;
  EXPECT_NE(design.out.find("prusa-slicer is not installed"), std::string::npos) << design.out;
  EXPECT_NE(design.err.find("prusa-slicer is not installed"), std::string::npos) << design.err;
  expect_plate_of(dir / "d", "pad_up", 1);
  const nlohmann::json plate = nlohmann::json::parse(read_file(dir / "d" / "plate.json"));
  EXPECT_TRUE(plate["gcode"].is_null());
  EXPECT_NE(plate["gcode_message"].get<std::string>().find("apt-get install prusa-slicer"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "d" / "plate.gcode"));
  // Without --plate there is no plate, and a rerun of solid removes the old one.
  const RunResult solid = run(dir, (dir / "no-slicer").string(), "solid d");
  ASSERT_EQ(solid.exit_code, 0) << solid.err;
  EXPECT_FALSE(fs::exists(dir / "d" / "plate.3mf"));
  EXPECT_FALSE(fs::exists(dir / "d" / "plate.json"));
}

TEST(PlateCli, GcodeRunsTheSlicerOnThePlateWithTheProfileAndReportsItsFigures) {
  const fs::path dir = testing::fresh_temp_dir();
  const std::string job = (testing::source_dir() / "examples" / "baxter" / "job.yaml").string();
  ASSERT_EQ(run(dir, "/usr/bin:/bin", "design " + shell_quoted(job) + " --out d").exit_code, 0);
  // A stand-in prusa-slicer (shell builtins only): it insists on the arguments tipforge must pass
  // and writes PrusaSlicer's closing comments.
  fs::create_directories(dir / "bin");
  write_text_file_atomically(dir / "bin" / "prusa-slicer", R"(#!/bin/sh
[ "$1" = --load ] && [ "${2##*/}" = tpu95a_prusaslicer.ini ] && [ -f "$2" ] || { echo "bad profile: $*"; exit 3; }
[ "$3" = --dont-arrange ] && [ "$4" = --export-gcode ] && [ "$5" = --output ] || { echo "bad flags: $*"; exit 3; }
[ "${7##*/}" = plate.3mf ] && [ -f "$7" ] || { echo "no plate: $*"; exit 3; }
printf 'G1 X1\n; filament used [mm] = 5432.1\n; filament used [g] = 15.8\n; estimated printing time (normal mode) = 2h 3m 4s\n' > "$6"
echo sliced
)");
  fs::permissions(dir / "bin" / "prusa-slicer", fs::perms::owner_all);
  const RunResult solid = run(dir, (dir / "bin").string(), "solid d --gcode --plate-orientation on_side");
  ASSERT_EQ(solid.exit_code, 0) << solid.err << read_file(dir / "d" / "plate.slicer.log");
  EXPECT_NE(solid.out.find("print time 123.1 min, filament 5.432 m (15.8 g)"), std::string::npos) << solid.out;
  expect_plate_of(dir / "d", "on_side", 0);
  const nlohmann::json plate = nlohmann::json::parse(read_file(dir / "d" / "plate.json"));
  EXPECT_DOUBLE_EQ(plate["gcode"]["print_time_s"].get<double>(), 7384.0);
  EXPECT_DOUBLE_EQ(plate["gcode"]["filament_mm"].get<double>(), 5432.1);
  EXPECT_EQ(plate["gcode"]["file"], "plate.gcode");
  EXPECT_NE(read_file(dir / "d" / "plate.slicer.log").find("sliced"), std::string::npos);
  // A slicer that fails: exit 2 naming its log, and no G-code left behind.
  write_text_file_atomically(dir / "bin" / "prusa-slicer", "#!/bin/sh\necho 'cannot slice'\nexit 1\n");
  fs::permissions(dir / "bin" / "prusa-slicer", fs::perms::owner_all);
  const RunResult failed = run(dir, (dir / "bin").string(), "solid d --gcode");
  EXPECT_EQ(failed.exit_code, 2) << failed.err;
  EXPECT_NE(failed.err.find("plate.slicer.log"), std::string::npos) << failed.err;
  EXPECT_FALSE(fs::exists(dir / "d" / "plate.gcode"));
  // A missing profile is bad input naming it.
  const RunResult missing = run(dir, (dir / "bin").string(), "solid d --gcode --print-profile nowhere.ini");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nowhere.ini"), std::string::npos) << missing.err;
  EXPECT_TRUE(fs::exists(dir / "d" / "tip_I.stl")) << "refused before the folder was cleared";
}

}  // namespace
}  // namespace tipforge
