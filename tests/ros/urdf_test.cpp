// Mass properties against closed forms, and the URDF / xacro files checked by the tools a ROS user
// has: xmllint (well-formed XML) and check_urdf (liburdfdom-tools). quickstart.sh installs both for
// `test`; without them the tool checks skip with a message.

#include "tipforge/ros/urdf.hpp"

#include "expect_error.hpp"
#include "external_tool.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cstdlib>
#include <regex>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

using testing::have;
using testing::run;

/// A box shaped like a Baxter tip body in its tip frame T: 15 x 13 x 36 mm, pad toward +y.
TriangleMesh tip_like_box() {
  TriangleMesh box = make_box(15, 13, 36, 40);
  transform_mesh(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.545, 4.5, -15));
  return box;
}

TEST(MassProperties, BoxMatchesTheClosedForm) {
  const double density = 1210;
  TriangleMesh box = make_box(40, 30, 50, 10);  // centred at the origin, mm
  const Eigen::Vector3d shift(10, -5, 7);
  transform_mesh(box, Eigen::Matrix3d::Identity(), shift);
  const MassProperties p = mass_properties(box, density);
  const double mass = 0.04 * 0.03 * 0.05 * density;
  EXPECT_NEAR(p.volume_m3, 0.04 * 0.03 * 0.05, 1e-12);
  EXPECT_NEAR(p.mass_kg, mass, 1e-9);
  EXPECT_NEAR((p.centre_m - shift * 1e-3).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.inertia_kg_m2(0, 0), mass / 12 * (0.03 * 0.03 + 0.05 * 0.05), 1e-12);
  EXPECT_NEAR(p.inertia_kg_m2(1, 1), mass / 12 * (0.04 * 0.04 + 0.05 * 0.05), 1e-12);
  EXPECT_NEAR(p.inertia_kg_m2(2, 2), mass / 12 * (0.04 * 0.04 + 0.03 * 0.03), 1e-12);
  EXPECT_NEAR(p.inertia_kg_m2(0, 1), 0.0, 1e-14);
  EXPECT_NEAR(p.inertia_kg_m2(1, 2), 0.0, 1e-14);
}

TEST(MassProperties, RotatedBoxHasTheRotatedTensorAndSphereItsOwn) {
  TriangleMesh box = make_box(40, 30, 50, 10);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d upright = mass_properties(box, 1000).inertia_kg_m2;
  transform_mesh(box, r, Eigen::Vector3d::Zero());
  const Eigen::Matrix3d turned = mass_properties(box, 1000).inertia_kg_m2;
  EXPECT_LT((turned - r * upright * r.transpose()).norm(), 1e-12);
  // A fine sphere r = 22 mm: I = 2/5 m r² (the polyhedron is a little smaller: 1 %).
  const TriangleMesh sphere = make_training_shape("sphere").mesh;
  const MassProperties p = mass_properties(sphere, 1000);
  const double expected = 0.4 * p.mass_kg * 0.022 * 0.022;
  EXPECT_NEAR(p.inertia_kg_m2(0, 0), expected, 0.01 * expected);
  EXPECT_NEAR(p.inertia_kg_m2(2, 2), p.inertia_kg_m2(1, 1), 0.01 * expected);
}

TEST(MassProperties, OpenOrInvertedMeshesAndBadDensitiesFail) {
  TriangleMesh box = make_box(10, 10, 10, 20);
  EXPECT_THROW_NAMING((void)mass_properties(box, 0), InvalidInput, "density");
  EXPECT_THROW_NAMING((void)mass_properties(box, std::nan("")), InvalidInput, "density");
  transform_mesh(box, Eigen::Vector3d(1, 1, -1).asDiagonal(), Eigen::Vector3d::Zero());
  for (auto& face : box.faces) std::swap(face[1], face[2]);  // undo transform_mesh's flip: inward faces
  EXPECT_THROW_NAMING((void)mass_properties(box, 1000), InvalidInput, "positive volume");
  EXPECT_THROW_NAMING((void)mass_properties(TriangleMesh{}, 1000), InvalidInput, "positive volume");
}

TEST(TipUrdf, BaxterFilesNameTheRethinkFramesAndNumbers) {
  const fs::path dir = testing::fresh_temp_dir();
  const TriangleMesh tip = tip_like_box();
  const UrdfFiles files = write_tip_urdf(dir, "I", "tip_I.stl", tip, "baxter_electric");
  const std::string urdf = read_file(files.urdf);
  const std::string xacro = read_file(files.xacro);
  for (const char* part : {"<link name=\"right_gripper_r_finger\">", "<link name=\"right_gripper_r_finger_tip\">",
                           "<origin xyz=\"0 -0.01725 0.075\" rpy=\"0 0 0\"/>",
                           "package://rethink_ee_description/meshes/electric_gripper/fingers/tip_I.stl",
                           "scale=\"0.001 0.001 0.001\"", "snippet: begin", "snippet: end"}) {
    EXPECT_NE(urdf.find(part), std::string::npos) << part;
  }
  for (const char* part :
       {"name=\"finger_tip_xacro\"", "params=\"parent_link reflect grasp *joint_origin\"", "${pi*(g_reflect+1)/2}",
        "<xacro:insert_block name=\"joint_origin\"/>", "${parent_link}_tip"}) {
    EXPECT_NE(xacro.find(part), std::string::npos) << part;
  }
  // The collision box is the tip's bounding box in metres; the mass is TPU 95A's.
  const Eigen::AlignedBox3d box = bounding_box(tip);
  EXPECT_LT((files.collision_box_m.min() - box.min() * 1e-3).norm(), 1e-12);
  EXPECT_LT((files.collision_box_m.max() - box.max() * 1e-3).norm(), 1e-12);
  EXPECT_NEAR(files.mass.mass_kg, 15 * 13 * 36 * 1e-9 * tpu95a_density_kg_m3, 1e-9);
  const std::regex mass(R"re(<mass value="([0-9.e-]+)"/>)re");
  std::smatch m;
  const std::string tip_part = urdf.substr(urdf.find("snippet: begin"));
  ASSERT_TRUE(std::regex_search(tip_part, m, mass));
  EXPECT_NEAR(std::stod(m[1].str()), files.mass.mass_kg, 1e-9 * files.mass.mass_kg);
}

TEST(TipUrdf, OtherMountsGetAGenericFingerLinkAndMacro) {
  const fs::path dir = testing::fresh_temp_dir();
  UrdfOptions options;
  options.mesh_folder_uri = "package://my_tips/meshes";
  const UrdfFiles files = write_tip_urdf(dir, "flat", "tip_flat.stl", tip_like_box(), "franka_hand", options);
  const std::string urdf = read_file(files.urdf);
  EXPECT_NE(urdf.find("<link name=\"finger\"/>"), std::string::npos);
  EXPECT_NE(urdf.find("package://my_tips/meshes/tip_flat.stl"), std::string::npos);
  EXPECT_NE(read_file(files.xacro).find("name=\"tipforge_tip_flat\""), std::string::npos);
  EXPECT_THROW_NAMING((void)write_tip_urdf(dir, "a b", "x.stl", tip_like_box(), "x"), InvalidInput, "a b");
}

TEST(TipUrdf, FilesAreWellFormedXmlAndCheckUrdfAcceptsTheRobot) {
  const fs::path dir = testing::fresh_temp_dir();
  const UrdfFiles baxter = write_tip_urdf(dir, "I", "tip_I.stl", tip_like_box(), "baxter_electric");
  const UrdfFiles other = write_tip_urdf(dir, "II", "tip_II.stl", tip_like_box(), "other_mount");
  std::string out;
  if (!have("xmllint")) {
    GTEST_SKIP() << "xmllint (libxml2-utils) not installed: XML well-formedness check skipped";
  }
  for (const fs::path& file : {baxter.urdf, baxter.xacro, other.urdf, other.xacro}) {
    EXPECT_EQ(run("xmllint --noout '" + file.string() + "'", dir / "xmllint.txt", out), 0) << file << "\n" << out;
  }
  if (!have("check_urdf")) {
    GTEST_SKIP() << "check_urdf (liburdfdom-tools) not installed: URDF check skipped";
  }
  ASSERT_EQ(run("check_urdf '" + baxter.urdf.string() + "'", dir / "check.txt", out), 0) << out;
  EXPECT_NE(out.find("Successfully Parsed XML"), std::string::npos) << out;
  EXPECT_NE(out.find("root Link: right_gripper_r_finger has 1 child(ren)"), std::string::npos) << out;
  EXPECT_NE(out.find("child(1):  right_gripper_r_finger_tip"), std::string::npos) << out;
  ASSERT_EQ(run("check_urdf '" + other.urdf.string() + "'", dir / "check2.txt", out), 0) << out;
  // A broken file is refused, so the check can fail.
  write_text_file_atomically(dir / "broken.urdf", read_file(baxter.urdf).substr(0, 400));
  EXPECT_NE(run("check_urdf '" + (dir / "broken.urdf").string() + "'", dir / "check3.txt", out), 0) << out;
}

}  // namespace
}  // namespace tipforge
