// Runs the built `tipforge` executable (TIPFORGE_EXECUTABLE) and checks exit codes and outputs.

#include "cli_run.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

using RunResult = testing::CliRun;
using testing::shell_quoted;

// Runs `tipforge <arguments>` in `dir` (arguments are passed to the shell as written).
RunResult run(const fs::path& dir, const std::string& arguments) {
  return testing::run_in(dir, TIPFORGE_EXECUTABLE, arguments);
}

TEST(Cli, Version) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult r = run(dir, "--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tipforge "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find('.'), std::string::npos) << r.out;
}

TEST(Cli, Help) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult r = run(dir, "--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"inspect", "shapes", "--templates", "--verbose", "--quiet", "--version"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << " missing from:\n" << r.out;
  }
  const RunResult sub = run(dir, "inspect --help");
  EXPECT_EQ(sub.exit_code, 0) << sub.err;
  EXPECT_NE(sub.out.find("--json"), std::string::npos) << sub.out;
}

TEST(Cli, ShapesThenInspectEachAsJson) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult shapes = run(dir, "shapes --out shapes");
  ASSERT_EQ(shapes.exit_code, 0) << shapes.err;
  for (const auto& name : training_shape_names()) {
    SCOPED_TRACE(name);
    const fs::path file = dir / "shapes" / (name + ".stl");
    ASSERT_TRUE(fs::is_regular_file(file));
    const RunResult r = run(dir, "inspect --json " + shell_quoted(file.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.at("closed").get<bool>());
    EXPECT_TRUE(j.at("manifold").get<bool>());
    EXPECT_TRUE(j.at("consistently_oriented").get<bool>());
    EXPECT_EQ(j.at("components").get<int>(), 1);
    EXPECT_EQ(j.at("boundary_edges").get<int>(), 0);
    EXPECT_EQ(j.at("non_manifold_edges").get<int>(), 0);
    EXPECT_GT(j.at("vertices").get<int>(), 0);
    EXPECT_GT(j.at("triangles").get<int>(), 0);
    EXPECT_EQ(j.at("degenerate_faces_dropped").get<int>(), 0);
    EXPECT_TRUE(j.at("warnings").is_array());
    ASSERT_TRUE(j.at("volume_mm3").is_number());
    const double volume = j.at("volume_mm3").get<double>();
    EXPECT_GT(volume, 0);
    EXPECT_NEAR(volume / make_training_shape(name).analytic_volume_mm3, 1.0, 0.01);
    const auto min = j.at("bbox_mm").at("min").get<std::vector<double>>();
    const auto max = j.at("bbox_mm").at("max").get<std::vector<double>>();
    ASSERT_EQ(min.size(), 3u);
    ASSERT_EQ(max.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_GT(max[k] - min[k], 20.0);
  }
}

TEST(Cli, InspectUnitScalesAndTableIsHuman) {
  const fs::path dir = testing::fresh_temp_dir();
  ASSERT_EQ(run(dir, "-q shapes --out s --format ply").exit_code, 0);
  const RunResult json = run(dir, "inspect s/box.ply --unit cm --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_NEAR(j.at("volume_mm3").get<double>(), 40.0 * 30 * 50 * 1000, 1.0);
  const RunResult table = run(dir, "inspect s/box.ply");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("closed"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("yes"), std::string::npos) << table.out;
}

TEST(Cli, OpenMeshHasNullVolume) {
  const fs::path dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "open.stl",
                             "solid open\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                             "endloop\nendfacet\nendsolid open\n");
  const RunResult r = run(dir, "inspect open.stl --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("closed").get<bool>());
  EXPECT_TRUE(j.at("volume_mm3").is_null());
  EXPECT_EQ(j.at("boundary_edges").get<int>(), 3);
}

TEST(Cli, MissingFileIsInputError) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult r = run(dir, "inspect no_such_mesh.stl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_mesh.stl"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tipforge: error:"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Cli, BadUnitIsAnError) {
  const fs::path dir = testing::fresh_temp_dir();
  ASSERT_EQ(run(dir, "-q shapes --out s").exit_code, 0);
  for (const char* unit : {"furlong", "-3", "0"}) {
    const RunResult r = run(dir, std::string("inspect s/box.stl --unit ") + unit);
    EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << unit << ": exit " << r.exit_code;
    EXPECT_NE(r.err.find("--unit"), std::string::npos) << r.err;
  }
}

TEST(Cli, UsageErrorsExitOne) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult unknown = run(dir, "frobnicate");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("frobnicate"), std::string::npos) << unknown.err;
  EXPECT_EQ(run(dir, "").exit_code, 1);
  EXPECT_EQ(run(dir, "inspect").exit_code, 1);
  EXPECT_EQ(run(dir, "inspect a.stl --bogus").exit_code, 1);
  EXPECT_EQ(run(dir, "shapes").exit_code, 1);
  EXPECT_EQ(run(dir, "shapes --out x --format obj").exit_code, 1);
  EXPECT_EQ(run(dir, "-v -q shapes --list").exit_code, 1);
  EXPECT_FALSE(fs::exists(dir / "x"));
}

TEST(Cli, MistypedCommandGetsADidYouMean) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult r = run(dir, "desing job.yaml --out x");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown command 'desing'; did you mean 'design'?"), std::string::npos) << r.err;
  const RunResult far = run(dir, "frobnicate");
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

TEST(Cli, InspectWarnsWhenTheSizeLooksWrongForTheUnit) {
  const fs::path dir = testing::fresh_temp_dir();
  ASSERT_EQ(run(dir, "-q shapes --out s").exit_code, 0);
  // The 50 mm box read as if its file were in micrometres (0.05 mm): likely mm.
  const RunResult tiny = run(dir, "inspect s/box.stl --unit 0.001 --json");
  ASSERT_EQ(tiny.exit_code, 0) << tiny.err;
  EXPECT_NE(tiny.err.find("likely mm"), std::string::npos) << tiny.err;
  EXPECT_NE(tiny.err.find("--unit"), std::string::npos) << tiny.err;
  const nlohmann::json j = nlohmann::json::parse(tiny.out);
  ASSERT_EQ(j.at("warnings").size(), 1u);
  // Read as metres it is 50 m long: likely mm again.
  EXPECT_NE(run(dir, "inspect s/box.stl --unit m").err.find("likely mm"), std::string::npos);
  EXPECT_EQ(run(dir, "inspect s/box.stl").err.find("likely"), std::string::npos);
}

TEST(Cli, TemplatesFlagIsChecked) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult r = run(dir, "--templates no_such_dir shapes --list");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_dir"), std::string::npos) << r.err;
  fs::create_directories(dir / "templates");
  EXPECT_EQ(run(dir, "--templates templates shapes --list").exit_code, 0);
}

TEST(Cli, ShapesListAndFormats) {
  const fs::path dir = testing::fresh_temp_dir();
  const RunResult list = run(dir, "shapes --list");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const auto& name : training_shape_names()) EXPECT_NE(list.out.find(name), std::string::npos) << name;
  ASSERT_EQ(run(dir, "--quiet shapes --out three --format 3mf").exit_code, 0);
  for (const auto& name : training_shape_names()) EXPECT_TRUE(fs::is_regular_file(dir / "three" / (name + ".3mf")));
  const RunResult r = run(dir, "inspect --json three/cone.3mf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).at("closed").get<bool>());
}

// mount-check's exit code: 0 for Baxter's stated press fit on the maker's finger (the TPU slot at
// clearance 0), 4 once the slot is narrower than that fit allows.
TEST(Cli, MountCheckAcceptsTheStatedPressFitAndExitsFourBeyondIt) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const fs::path dir = testing::fresh_temp_dir();
  const std::string finger = " --finger " + shell_quoted((data / "baxter" / "standard_narrow.STL").string());
  const RunResult fit = run(dir, "mount-check --gripper baxter_electric" + finger);
  EXPECT_EQ(fit.exit_code, 0) << fit.out << fit.err;
  EXPECT_NE(fit.out.find("press fit: they overlap by"), std::string::npos) << fit.out;
  EXPECT_NE(fit.out.find(": kept)"), std::string::npos) << fit.out;
  std::string text = read_file(testing::source_dir() / "templates" / "mounts" / "baxter_electric.yaml");
  const std::string slot = "  clearance_mm: 0.0 ";
  ASSERT_NE(text.find(slot), std::string::npos);
  text.replace(text.find(slot), slot.size(), "  clearance_mm: -0.2 ");
  write_text_file_atomically(dir / "tight.yaml", text);
  const RunResult tight = run(dir, "mount-check --gripper baxter_electric --mount tight.yaml" + finger);
  EXPECT_EQ(tight.exit_code, 4) << tight.out << tight.err;
  EXPECT_NE(tight.out.find("NOT kept, they collide"), std::string::npos) << tight.out;
}

}  // namespace
}  // namespace tipforge
