// The written STL checked by the tools a user prints with: admesh (topology) and PrusaSlicer
// (manifold, one part, slices to G-code). Each test skips with a message when its tool is absent.
// Kept to a few runs: prusa-slicer takes seconds per call.

#include "external_tool.hpp"
#include "solid_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/solid/solid.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>

namespace tipforge {
namespace {

namespace fs = std::filesystem;

using testing::have;
using testing::run;

/// The integer after `label` and a colon in admesh's report ("Number of parts       :     1").
long field(const std::string& text, const std::string& label, int column = 0) {
  std::smatch m;
  const std::regex re(label + R"(\s*:\s*(\d+)(?:\s+(\d+))?)");
  if (!std::regex_search(text, m, re)) return -1;
  return std::stol(m[static_cast<std::size_t>(column + 1)].matched ? m[static_cast<std::size_t>(column + 1)].str()
                                                                   : m[1].str());
}

fs::path write_tip(const fs::path& dir, const std::string& name, const PadSurface& surface) {
  const SolidResult r = build_fingertip_solid(surface, testing::baxter_mount());
  EXPECT_TRUE(r.valid);
  const fs::path path = dir / (name + ".stl");
  write_stl(path, r.mesh);
  return path;
}

TEST(ExternalTools, AdmeshFindsNothingToRepair) {
  if (!have("admesh")) GTEST_SKIP() << "admesh not installed: STL check with admesh skipped";
  const fs::path dir = testing::fresh_temp_dir();
  for (const auto& [name, surface] :
       {std::pair<std::string, PadSurface>{"flat", {[](double, double) { return 0.0; }, 15, 20}},
        std::pair<std::string, PadSurface>{
            "cradle", {[](double x, double y) { return 15 - std::sqrt(225 - x * x - y * y); }, 15, 20}}}) {
    SCOPED_TRACE(name);
    const fs::path stl = write_tip(dir, name, surface);
    std::string out;
    // admesh checks, then repairs in memory; the first column of its table is the file as written.
    ASSERT_EQ(run("admesh '" + stl.string() + "'", dir / (name + ".admesh.txt"), out), 0) << out;
    EXPECT_EQ(field(out, "Total disconnected facets"), 0) << out;
    EXPECT_EQ(field(out, "Backwards edges"), 0) << out;
    EXPECT_EQ(field(out, "Number of parts"), 1) << out;
    EXPECT_EQ(field(out, "Degenerate facets"), 0) << out;
    EXPECT_EQ(field(out, "Facets reversed"), 0) << out;
  }
}

TEST(ExternalTools, PrusaSlicerSeesOneManifoldPartAndSlicesIt) {
  if (!have("prusa-slicer")) GTEST_SKIP() << "prusa-slicer not installed: slicer check skipped";
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path stl = write_tip(dir, "groove", {[](double x, double) { return std::abs(x); }, 15, 20});
  std::string info;
  ASSERT_EQ(run("prusa-slicer --info '" + stl.string() + "'", dir / "info.txt", info), 0) << info;
  EXPECT_NE(info.find("manifold = yes"), std::string::npos) << info;
  EXPECT_NE(info.find("number_of_parts =  1"), std::string::npos) << info;
  std::string log;
  const fs::path gcode = dir / "groove.gcode";
  ASSERT_EQ(run("prusa-slicer --export-gcode '" + stl.string() + "' --output '" + gcode.string() + "'",
                dir / "slice.txt", log),
            0)
      << log;
  ASSERT_TRUE(fs::exists(gcode)) << log;
  EXPECT_GT(fs::file_size(gcode), 10000u);
}

// The block mounts' tips as the solid stage writes them (in the maker's link frame): admesh finds
// nothing to repair and PrusaSlicer sees one manifold part, for a flat and a curved pad each.
TEST(ExternalTools, GripperMountTipsPassAdmeshAndPrusaSlicer) {
  const bool admesh = have("admesh"), prusa = have("prusa-slicer");
  if (!admesh && !prusa) GTEST_SKIP() << "neither admesh nor prusa-slicer installed: STL checks skipped";
  const fs::path dir = testing::fresh_temp_dir();
  for (const std::string mount_name : {"franka_hand", "robotiq_2f85"}) {
    const MountTemplate mount =
        load_mount_template(testing::source_dir() / "templates/mounts" / (mount_name + ".yaml"));
    const double w = mount.pad.width_mm, l = mount.pad.length_mm;
    for (const auto& [name, surface] :
         {std::pair<std::string, PadSurface>{"flat", {[](double, double) { return 0.0; }, w, l}},
          std::pair<std::string, PadSurface>{"groove", {[](double x, double) { return 0.25 * std::abs(x); }, w, l}}}) {
      SCOPED_TRACE(mount_name + " " + name);
      const SolidResult r = build_fingertip_solid(surface, mount);
      ASSERT_TRUE(r.valid);
      const fs::path stl = dir / (mount_name + "_" + name + ".stl");
      write_stl(stl, mesh_in_link_frame(mount, r.mesh));
      std::string out;
      if (admesh) {
        ASSERT_EQ(run("admesh '" + stl.string() + "'", dir / (mount_name + name + ".admesh.txt"), out), 0) << out;
        EXPECT_EQ(field(out, "Total disconnected facets"), 0) << out;
        EXPECT_EQ(field(out, "Backwards edges"), 0) << out;
        EXPECT_EQ(field(out, "Number of parts"), 1) << out;
        EXPECT_EQ(field(out, "Degenerate facets"), 0) << out;
      }
      if (prusa) {
        ASSERT_EQ(run("prusa-slicer --info '" + stl.string() + "'", dir / (mount_name + name + ".info.txt"), out), 0)
            << out;
        EXPECT_NE(out.find("manifold = yes"), std::string::npos) << out;
        EXPECT_NE(out.find("number_of_parts =  1"), std::string::npos) << out;
      }
    }
  }
}

}  // namespace
}  // namespace tipforge
