// Block mounts (templates/mounts/franka_hand.yaml, robotiq_2f85.yaml): each template validates and
// gives a valid flat and curved solid; the holes are cut; the STL's link frame; loader errors
// name the file, line and key; and the pads sit where the stock pads grasp (../shared/data).

#include "expect_error.hpp"
#include "solid_test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/solid/solid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace tipforge {
namespace {

namespace fs = std::filesystem;

fs::path mount_file(const std::string& name) {
  return testing::source_dir() / "templates" / "mounts" / (name + ".yaml");
}

PadSurface flat(const MountTemplate& m) {
  return {[](double, double) { return 0.0; }, m.pad.width_mm, m.pad.length_mm};
}

TEST(BlockMount, BothTemplatesValidateAndGiveValidSolids) {
  for (const std::string name : {"franka_hand", "robotiq_2f85"}) {
    SCOPED_TRACE(name);
    const MountTemplate mount = load_mount_template(mount_file(name));
    EXPECT_EQ(mount.kind, MountKind::block);
    const MountGeometry g = mount_geometry(mount);
    EXPECT_TRUE(g.slot_profile.empty());
    EXPECT_NEAR(g.front_y, mount.block.base_centre_mm.y() + 0.5 * mount.block.base_size_mm.y(), 1e-12);
    // T in the link frame is a rotation about z (a quarter or half turn) with the origin kept.
    EXPECT_NEAR(mount.link_frame.rotation.col(2).z(), 1.0, 1e-12);
    // Without fit.mesh_* keys the maker's mesh is read in the link frame (the 2F-85); the Franka
    // template gives its own (assimp turns finger.dae from Z up to Y up).
    if (name == "robotiq_2f85") {
      EXPECT_NEAR((mount.fit.mesh_to_tip.rotation * mount.link_frame.rotation - Eigen::Matrix3d::Identity()).norm(), 0,
                  1e-12);
    }
    const double h = 0.5 * (mount.pad.max_height_mm - 1.0);
    for (const PadSurface& surface :
         {flat(mount), PadSurface{[h](double x, double) { return std::min(h, 0.3 * std::abs(x)); }, mount.pad.width_mm,
                                  mount.pad.length_mm}}) {
      const SolidResult r = build_fingertip_solid(surface, mount);
      EXPECT_TRUE(r.valid);
      for (const ValidationCheck& c : r.validation) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
      // The pad's contact reference is the template's (no shift needed for these surfaces).
      EXPECT_NEAR(r.pad_shift_mm, 0.0, 1e-12);
      EXPECT_NEAR(bounding_box(r.mesh).max().y(),
                  mount.fingertip_to_tip.translation.y() + (surface.height(mount.pad.width_mm / 2, 0)), 1e-6);
    }
  }
}

TEST(BlockMount, HolesAreCutAndTheFrankaBodyKeepsItsParts) {
  const MountTemplate with = load_mount_template(mount_file("franka_hand"));
  MountTemplate without = with;
  without.block.holes.clear();
  const SolidResult a = build_fingertip_solid(flat(with), with);
  const SolidResult b = build_fingertip_solid(flat(without), without);
  ASSERT_TRUE(a.valid && b.valid);
  // Two holes Ø3.4 × 15 with counterbores Ø6 × 3.5, cut through the 15 mm screw mount.
  double cut = 0;
  for (const MountHole& h : with.block.holes) {
    cut += pi / 4 *
           (h.counterbore_diameter_mm * h.counterbore_diameter_mm * h.counterbore_depth_mm +
            h.diameter_mm * h.diameter_mm * (h.depth_mm - h.counterbore_depth_mm));
  }
  EXPECT_NEAR(b.volume_mm3 - a.volume_mm3, cut, 0.03 * cut);  // 24-gons circumscribe the circles
  // The body reaches the carriage sledge (z down to 0.3 mm) and the screw mount's back (y −26).
  const Eigen::AlignedBox3d box = bounding_box(a.mesh);
  EXPECT_NEAR(box.min().z(), 0.3, 1e-6);
  EXPECT_NEAR(box.min().y(), -26.0, 1e-6);
  EXPECT_NEAR(box.max().z(), 54.5, 1e-6);
}

TEST(BlockMount, TheStlIsWrittenInTheMakersLinkFrame) {
  const MountTemplate mount = load_mount_template(mount_file("robotiq_2f85"));
  const SolidResult r = build_fingertip_solid(flat(mount), mount);
  const TriangleMesh in_link = mesh_in_link_frame(mount, r.mesh);
  // The pad grasps with the −x face of robotiq_85_left_finger_tip_link, at x = −25.26 mm.
  EXPECT_NEAR(bounding_box(in_link).min().x(), -25.26, 1e-6);
  const TriangleMesh back = mesh_in_tip_frame(mount, in_link);
  for (std::size_t i = 0; i < back.vertices.size(); ++i) {
    ASSERT_LT((back.vertices[i] - r.mesh.vertices[i]).norm(), 1e-9);
  }
  const MountTemplate franka = load_mount_template(mount_file("franka_hand"));
  const TriangleMesh finger = mesh_in_link_frame(franka, build_fingertip_solid(flat(franka), franka).mesh);
  EXPECT_NEAR(bounding_box(finger).min().y(), -0.02, 1e-6);  // the stock rubber tip's face
}

TEST(BlockMount, LoaderErrorsNameFileLineAndKey) {
  const std::string good = read_file(mount_file("robotiq_2f85"));
  const fs::path dir = testing::fresh_temp_dir();
  auto expect_error = [&](const std::string& from, const std::string& to, const std::string& words) {
    std::string text = good;
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path file = dir / "m.yaml";
    write_text_file_atomically(file, text);
    EXPECT_THROW_NAMING((void)load_mount_template(file), InvalidInput, file.string(), words);
  };
  expect_error("kind: block", "kind: blok", "did you mean 'block'");
  expect_error("kind: block\n", "kind: block\nrail:\n  web_width_mm: 2\n", "only for mounts of kind t_slot");
  expect_error("  base_size_mm: [22.0, 2.86, 38.0]\n", "", "block.base_size_mm");
  expect_error("      depth_mm: 1.8\n",
               "      depth_mm: 1.8\n      counterbore_diameter_mm: 2\n"
               "      counterbore_depth_mm: 1\n",
               "counterbore");
  expect_error("      depth_mm: 1.8", "      depth_mm: 2.5", "block.holes");  // into the wall under the pad
  expect_error("  y_axis: [-1, 0, 0]\n  z_axis: [0, 0, 1]\n\nblock",
               "  y_axis: [-1, 0, 0]\n  z_axis: [0, 0, -1]\n\nblock", "link_frame");
  expect_error("      axis: [0, 1, 0]", "      axis: [0, 0, 0]", "axis");
  expect_error("      diameter_mm: 2.5", "      diamter_mm: 2.5", "did you mean 'diameter_mm'");
  // The line of the bad key is named.
  const auto key = static_cast<std::ptrdiff_t>(good.find("      diameter_mm: 2.5"));
  const auto line = static_cast<std::size_t>(std::count(good.begin(), good.begin() + key, '\n')) + 1;
  expect_error("      diameter_mm: 2.5", "      diameter_mm: -2.5", ":" + std::to_string(line) + ":");
}

TEST(BlockMount, PadsSitWhereTheStockPadsGrasp) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  // The 2F-85's stock pad face: the lowest x of left_finger_tip.stl (metres) is the pad face.
  const TriangleMesh tip = load_mesh(data / "robotiq_2f85" / "left_finger_tip.stl", 1000.0).mesh;
  const MountTemplate robotiq = load_mount_template(mount_file("robotiq_2f85"));
  const Eigen::Vector3d pad_link = robotiq.link_frame.apply(robotiq.fingertip_to_tip.translation);
  EXPECT_NEAR(pad_link.x(), bounding_box(tip).min().x(), 0.01);
  // Franka: the visual mesh's rubber tip (the finger's lowest y of L, metres) is within 0.1 mm of
  // the xacro's rubber-tip box face, where our pad's reference is. The file is Z_UP and assimp
  // turns it Y_UP, (x, y, z) → (x, z, −y): the template's fit.mesh_* axes undo that.
  const TriangleMesh finger = load_mesh(data / "franka_hand" / "finger.dae", 1000.0).mesh;
  const MountTemplate franka = load_mount_template(mount_file("franka_hand"));
  const Eigen::Vector3d franka_pad = franka.link_frame.apply(franka.fingertip_to_tip.translation);
  EXPECT_NEAR(franka_pad.y(), -bounding_box(finger).max().z(), 0.1);
  TriangleMesh finger_in_link = finger;
  for (Eigen::Vector3d& v : finger_in_link.vertices) v = franka.link_frame.apply(franka.fit.mesh_to_tip.apply(v));
  EXPECT_NEAR(bounding_box(finger_in_link).min().y(), franka_pad.y(), 0.1);
  EXPECT_NEAR(bounding_box(finger_in_link).max().y(), 26.35, 0.01);  // the finger body's back
  EXPECT_NEAR(franka_pad.z(), 0.5 * (36.09 + 53.9), 0.5);            // the rubber tip's z range in finger.dae
}

}  // namespace
}  // namespace tipforge
