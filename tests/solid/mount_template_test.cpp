#include "tipforge/solid/mount.hpp"

#include "expect_error.hpp"
#include "solid_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace tipforge {
namespace {

namespace fs = std::filesystem;

std::string baxter_text() {
  return read_file(testing::source_dir() / "templates/mounts/baxter_electric.yaml");
}

/// The Baxter template with `from` replaced by `to` (which must occur), written to a temp file.
fs::path edited(const std::string& from, const std::string& to) {
  std::string text = baxter_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path path = testing::fresh_temp_dir() / "mount.yaml";
  write_text_file_atomically(path, text);
  return path;
}

/// The 1-based line of the first occurrence of `needle` in the Baxter template.
int line_of(const std::string& needle) {
  const std::string text = baxter_text();
  const auto at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string load_error(const fs::path& path, const std::map<std::string, std::string>& overrides = {}) {
  return testing::error_message<InvalidInput>([&] { (void)load_mount_template(path, overrides); });
}

TEST(MountTemplate, BaxterValuesAndDerivedSlot) {
  const MountTemplate m = testing::baxter_mount();
  EXPECT_EQ(m.name, "baxter_electric");
  EXPECT_DOUBLE_EQ(m.slot.clearance_mm, 0.0);  // TPU 95A, line to line (docs/printing.md)
  EXPECT_DOUBLE_EQ(m.fit.clearance_mm, -0.1);  // a press fit on the maker's mesh
  EXPECT_DOUBLE_EQ(m.slot.min_wall_mm, 1.5);
  EXPECT_DOUBLE_EQ(m.rail.flange_width_mm, 8.99);
  EXPECT_TRUE(m.fingertip_to_tip.rotation.isApprox((Eigen::Matrix3d() << -1, 0, 0, 0, 0, 1, 0, 1, 0).finished()));

  const MountGeometry g = mount_geometry(m);
  const double c = m.slot.clearance_mm;
  double min_x = 1e9, max_x = -1e9, max_y = -1e9;
  for (const auto& p : g.slot_profile)
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x()), max_y = std::max(max_y, p.y());
  EXPECT_NEAR(max_x - min_x, m.rail.flange_width_mm + 2 * c, 1e-12);  // chamber
  EXPECT_NEAR(0.5 * (max_x + min_x), m.rail.centre_x_mm, 1e-12);
  EXPECT_NEAR(max_y, m.rail.flange_top_y_mm + m.rail.ridge_height_mm + c, 1e-12);  // ridge channel
  EXPECT_NEAR(g.slot_roof_y, max_y, 1e-12);
  EXPECT_NEAR(g.front_y, g.slot_roof_y + m.slot.min_wall_mm, 1e-12);
  EXPECT_NEAR(g.back_y, m.rail.flange_bottom_y_mm - c - m.slot.neck_depth_mm, 1e-12);
  EXPECT_NEAR(g.slot_top_z, m.rail.end_z_mm + c, 1e-12);
  EXPECT_NEAR(g.top_z - g.bottom_z, m.body.length_mm, 1e-12);
  EXPECT_NEAR(g.max_x - g.min_x, m.body.width_mm, 1e-12);
  // The neck at the back face: web + 2c wide.
  for (const auto& p : g.slot_profile) {
    if (std::abs(p.y() - g.back_y) < 1e-12) {
      EXPECT_NEAR(std::abs(p.x() - m.rail.centre_x_mm), m.rail.web_width_mm / 2 + c, 1e-12);
    }
  }
  EXPECT_GT(g.slot_area_mm2, 0);
  EXPECT_GT(g.volume_mm3, 0);
  // The flat tip's plane lies above the body's front face, so a flat pad is not shifted.
  EXPECT_GT(m.fingertip_to_tip.translation.y(), g.front_y + m.pad.min_height_mm);
}

TEST(MountTemplate, UnknownKeyNamesFileLineAndKey) {
  const fs::path path = edited("  cap_mm: 3.0", "  cap_mm: 3.0\n  clearence_mm: 0.3");
  const std::string message = load_error(path);
  EXPECT_NE(message.find(path.string() + ":" + std::to_string(line_of("  cap_mm: 3.0") + 1) + ": slot.clearence_mm"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("unknown key"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'clearance_mm'"), std::string::npos) << message;
}

TEST(MountTemplate, UnknownSectionAndDuplicateKey) {
  EXPECT_NE(load_error(edited("body:", "bodyy:\n  x: 1\nbody:")).find("bodyy: unknown key"), std::string::npos);
  EXPECT_NE(
      load_error(edited("  width_mm: 15.0\n  length_mm: 36.0", "  width_mm: 15.0\n  width_mm: 16.0\n  length_mm: 36.0"))
          .find("body.width_mm: duplicate key"),
      std::string::npos);
}

TEST(MountTemplate, MissingRequiredKeyAndWrongVersion) {
  const std::string missing = load_error(edited("  web_width_mm: 2.52\n", ""));
  EXPECT_NE(missing.find("missing required key 'rail.web_width_mm'"), std::string::npos) << missing;
  const std::string version = load_error(edited("tipforge_mount: 1", "tipforge_mount: 2"));
  EXPECT_NE(version.find("unsupported mount schema version"), std::string::npos) << version;
  EXPECT_THROW_NAMING((void)load_mount_template(testing::fresh_temp_dir() / "absent.yaml"), IoError, "absent.yaml",
                      "file not found");
  EXPECT_NE(load_error(edited("rail:", "rail: [")).find("not valid YAML"), std::string::npos);
}

TEST(MountTemplate, BadValuesNameTheKeyAndLine) {
  const std::string negative =
      load_error(edited("  width_mm: 15.0\n  length_mm: 36.0", "  width_mm: -15\n  length_mm: 36.0"));
  EXPECT_NE(negative.find(":" + std::to_string(line_of("  width_mm: 15.0\n  length_mm: 36.0")) +
                          ": body.width_mm: expected a positive number"),
            std::string::npos)
      << negative;
  const std::string text = load_error(edited("origin_mm: [-0.545, 9.2, -16.9]", "origin_mm: [-0.545, 9.2]"));
  EXPECT_NE(text.find("fingertip_frame.origin_mm: expected a list of 3 finite numbers"), std::string::npos) << text;
  const std::string word = load_error(edited("clearance_mm: 0.0 ", "clearance_mm: tight "));
  EXPECT_NE(word.find("slot.clearance_mm: expected a finite number"), std::string::npos) << word;
}

TEST(MountTemplate, InconsistentTemplatesAreRejected) {
  // A lip so deep that the tip's back face would cut into the finger behind the rail.
  const std::string deep = load_error(edited("neck_depth_mm: 2.6", "neck_depth_mm: 4.0"));
  EXPECT_NE(deep.find("slot.neck_depth_mm"), std::string::npos) << deep;
  EXPECT_NE(deep.find("back_limit_y_mm"), std::string::npos) << deep;
  // A body too narrow for the slot plus its side walls.
  EXPECT_NE(load_error(edited("width_mm: 15.0", "width_mm: 11.0")).find("body.width_mm"), std::string::npos);
  // The pad normal must be the body's front normal.
  EXPECT_NE(load_error(edited("x_axis: [-1, 0, 0]\n  y_axis: [0, 0, 1]\n  z_axis: [0, 1, 0]",
                              "x_axis: [1, 0, 0]\n  y_axis: [0, 1, 0]\n  z_axis: [0, 0, 1]"))
                .find("fingertip_frame.z_axis"),
            std::string::npos);
  // A left-handed frame.
  EXPECT_NE(load_error(edited("x_axis: [-1, 0, 0]", "x_axis: [1, 0, 0]")).find("fingertip_frame"), std::string::npos);
  // The pad centre off the body.
  EXPECT_NE(load_error(edited("origin_mm: [-0.545, 9.2, -16.9]", "origin_mm: [-0.545, 9.2, 20]"))
                .find("fingertip_frame.origin_mm"),
            std::string::npos);
}

TEST(MountTemplate, Overrides) {
  const fs::path path = testing::source_dir() / "templates/mounts/baxter_electric.yaml";
  const MountTemplate m = load_mount_template(path, {{"slot.clearance_mm", "-0.1"},
                                                     {"pad.max_height_mm", "14"},
                                                     {"fingertip_frame.origin_mm", "[-0.545, 9.5, -15]"}});
  EXPECT_DOUBLE_EQ(m.slot.clearance_mm, -0.1);
  EXPECT_DOUBLE_EQ(m.pad.max_height_mm, 14);
  EXPECT_TRUE(m.fingertip_to_tip.translation.isApprox(Eigen::Vector3d(-0.545, 9.5, -15)));
  const MountGeometry g = mount_geometry(m);
  EXPECT_NEAR(g.slot_roof_y, m.rail.flange_top_y_mm + m.rail.ridge_height_mm - 0.1, 1e-12);

  const std::string unknown = load_error(path, {{"slot.clerance_mm", "0.1"}});
  EXPECT_NE(unknown.find("override slot.clerance_mm: unknown mount key; did you mean 'slot.clearance_mm'"),
            std::string::npos)
      << unknown;
  EXPECT_NE(load_error(path, {{"slot.min_wall_mm", "-1"}}).find("override slot.min_wall_mm: expected a positive"),
            std::string::npos);
  // An override that makes the template inconsistent names the override.
  const std::string inconsistent = load_error(path, {{"slot.neck_depth_mm", "5"}});
  EXPECT_NE(inconsistent.find("after overrides slot.neck_depth_mm=5"), std::string::npos) << inconsistent;
}

}  // namespace
}  // namespace tipforge
