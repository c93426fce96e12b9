#include "tipforge/contact/example_grasps.hpp"

#include "contact_test_support.hpp"
#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/contact/contacts.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/job.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace tipforge {
namespace {

using testing::grasp_spec;
using testing::LogCapture;
using testing::sampled_object;

ObjectSpec box_spec(double scale_to_mm = 1.0) {
  ObjectSpec spec;
  spec.name = "crate";
  spec.scale_to_mm = scale_to_mm;
  spec.unit = scale_to_mm == 1.0 ? "mm" : "m";
  spec.where.file = "job.yaml";
  spec.where.line = 4;
  return spec;
}

TEST(SnapGrasp, ContactsOnTheSurfaceStayAndTIsOrthogonalised) {
  const AabbTree tree(make_box(40, 30, 50));
  LogCapture log;
  const Grasp grasp = snap_grasp(grasp_spec({-20, 1, 2}, {20, 1, 2}, {0.5, 0, 3}, "flat"), box_spec(), 0, tree);
  EXPECT_TRUE(log.warnings.empty());
  EXPECT_NEAR((grasp.c1 - Eigen::Vector3d(-20, 1, 2)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.c2 - Eigen::Vector3d(20, 1, 2)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.n1 - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.n2 - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.t - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);
  EXPECT_EQ(grasp.label, "flat");
  EXPECT_FALSE(grasp.automatic);
}

TEST(SnapGrasp, PoseWithoutWidthCastsTheClosingLineOntoTheMesh) {
  // A pose's two points on its closing line (x), 3 mm above the centre: the contacts are the box
  // faces at x = -20 and x = 20, finger 1 on the c1 side, whatever the points' spacing.
  const AabbTree tree(make_box(40, 30, 50));
  GraspSpec spec = grasp_spec({1, 0, 3}, {-1, 0, 3}, {0, 0, 1}, "pose");
  spec.contacts_on_line = true;
  const Grasp grasp = snap_grasp(spec, box_spec(), 0, tree);
  EXPECT_NEAR((grasp.c1 - Eigen::Vector3d(20, 0, 3)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.c2 - Eigen::Vector3d(-20, 0, 3)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.n1 - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.t - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);
  // A line that misses the box names the grasp and suggests a width.
  GraspSpec off = grasp_spec({-1, 100, 0}, {1, 100, 0}, {0, 0, 1}, "");
  off.contacts_on_line = true;
  EXPECT_THROW_NAMING((void)snap_grasp(off, box_spec(), 3, tree), InvalidInput, "job.yaml:4", "grasps[3]", "misses",
                      "width");
}

TEST(SnapGrasp, TheGraspImportExampleGivesItsContacts) {
  // examples/grasp_import: ACRONYM-layout poses in metres on the box, a JSON file on the cylinder.
  const Job job =
      load_job(::tipforge::testing::source_dir() / "examples" / "grasp_import" / "job.yaml", training_shape_names());
  ASSERT_EQ(job.objects.size(), 2u);
  const std::vector<double> openings = {40, 50, 30, 40, 40};  // box: across x, z, y; cylinder: both
  std::size_t k = 0;
  for (const ObjectSpec& spec : job.objects) {
    const LoadedObject object = load_object(spec, object_sampling_options(job, spec));
    const AabbTree tree(object.mesh);
    for (std::size_t g = 0; g < spec.grasps.size(); ++g, ++k) {
      const Grasp grasp = snap_grasp(spec.grasps[g], spec, g, tree);
      ASSERT_LT(k, openings.size());
      EXPECT_NEAR((grasp.c2 - grasp.c1).norm(), openings[k], 1e-6) << spec.name << " " << spec.grasps[g].label;
      EXPECT_LT(std::abs(grasp.t.dot(grasp.c2 - grasp.c1)), 1e-9);
      EXPECT_LT(grasp.n1.dot(grasp.c2 - grasp.c1), 0.0);  // finger 1's contact faces away from finger 2
    }
  }
  EXPECT_EQ(k, openings.size());
  // The box's top grasp approaches downward (the hand's z is world -z).
  const Grasp top = snap_grasp(job.objects[0].grasps[0], job.objects[0], 0, AabbTree(make_box(40, 30, 50)));
  EXPECT_NEAR(top.t.z(), -1.0, 1e-12);
  EXPECT_NEAR(top.c1.z(), 15.0, 1e-6);
}

TEST(SnapGrasp, ScalesFromTheMeshUnit) {
  const AabbTree tree(make_box(40, 30, 50));
  const Grasp grasp = snap_grasp(grasp_spec({-0.02, 0, 0}, {0.02, 0, 0}, {0, 0, 1}), box_spec(1000.0), 0, tree);
  EXPECT_NEAR((grasp.c1 - Eigen::Vector3d(-20, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((grasp.c2 - Eigen::Vector3d(20, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(SnapGrasp, WarnsWhenAContactMovesMoreThanAMillimetre) {
  const AabbTree tree(make_box(40, 30, 50));
  LogCapture log;
  const Grasp grasp = snap_grasp(grasp_spec({-22, 0, 0}, {20.5, 0, 0}, {0, 0, 1}), box_spec(), 3, tree);
  EXPECT_NEAR(grasp.c1.x(), -20.0, 1e-9);
  EXPECT_NEAR(grasp.c2.x(), 20.0, 1e-9);
  ASSERT_EQ(log.warnings.size(), 1U);  // 2 mm warns, 0.5 mm does not
  EXPECT_NE(log.warnings[0].find("grasps[3].c1"), std::string::npos) << log.warnings[0];
  EXPECT_NE(log.warnings[0].find("crate"), std::string::npos) << log.warnings[0];
}

TEST(SnapGrasp, FailsPastTheLimit) {
  const AabbTree tree(make_box(40, 30, 50));
  try {
    (void)snap_grasp(grasp_spec({-20, 0, 0}, {26, 0, 0}, {0, 0, 1}), box_spec(), 1, tree);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("job.yaml:4"), std::string::npos) << message;
    EXPECT_NE(message.find("grasps[1].c2"), std::string::npos) << message;
    EXPECT_NE(message.find("crate"), std::string::npos) << message;
  }
  SnapOptions strict;
  strict.limit_mm = 0.1;
  EXPECT_THROW_NAMING((void)snap_grasp(grasp_spec({-20.5, 0, 0}, {20, 0, 0}, {0, 0, 1}), box_spec(), 0, tree, strict),
                      InvalidInput, "job.yaml:4", "grasps[0].c1", "grasping.snap_limit_mm");
}

TEST(SnapGrasp, BadFingerDirectionsAndCoincidentContactsFail) {
  const AabbTree tree(make_box(40, 30, 50));
  EXPECT_THROW_NAMING((void)snap_grasp(grasp_spec({-20, 0, 0}, {20, 0, 0}, {2, 0, 0}), box_spec(), 0, tree),
                      InvalidInput, "job.yaml:4", "grasps[0].t", "parallel to the grasp axis");
  EXPECT_THROW_NAMING((void)snap_grasp(grasp_spec({-20, 0, 0}, {20, 0, 0}, {0, 0, 0}), box_spec(), 0, tree),
                      InvalidInput, "job.yaml:4", "grasps[0].t", "non-zero finite finger direction");
  EXPECT_THROW_NAMING((void)snap_grasp(grasp_spec({-20, 0, 0}, {-20, 0, 0}, {0, 0, 1}), box_spec(), 0, tree),
                      InvalidInput, "job.yaml:4", "grasps[0]", "same point");
  EXPECT_THROW_NAMING((void)snap_grasp(grasp_spec({NAN, 0, 0}, {20, 0, 0}, {0, 0, 1}), box_spec(), 0, tree),
                      InvalidInput, "job.yaml:4", "grasps[0].c1", "finite coordinates");
}

void expect_valid_automatic_grasps(const std::vector<Grasp>& grasps, const AabbTree& tree,
                                   const AutoGraspOptions& options) {
  for (const Grasp& g : grasps) {
    const double opening = (g.c2 - g.c1).norm();
    EXPECT_GE(opening, options.min_opening_mm);
    EXPECT_LE(opening, options.max_opening_mm);
    EXPECT_LE((g.n1 + g.n2).norm(), options.antipodal_tolerance + 1e-12);
    EXPECT_NEAR(g.t.norm(), 1.0, 1e-12);
    EXPECT_NEAR(g.t.dot((g.c2 - g.c1).normalized()), 0.0, 1e-9);
    EXPECT_LT(tree.closest_point(g.c1).distance, 1e-6);
    EXPECT_LT(tree.closest_point(g.c2).distance, 1e-6);
    EXPECT_TRUE(g.automatic);
    // Outward normals: n1 points back against the axis, n2 along it.
    EXPECT_LT(g.n1.dot(g.c2 - g.c1), 0.0);
    EXPECT_GT(g.n2.dot(g.c2 - g.c1), 0.0);
  }
}

TEST(AutomaticGrasps, SatisfyOpeningRangeAndAntipodalTolerance) {
  const LoadedObject cylinder = sampled_object("cylinder", make_cylinder(20, 50), 1.0);
  const AabbTree tree(cylinder.mesh);
  AutoGraspOptions options;
  options.min_opening_mm = 5;
  options.max_opening_mm = 45;  // excludes rim-to-rim and the 50 mm axis
  options.antipodal_tolerance = 0.2;
  const std::vector<Grasp> grasps = automatic_grasps(tree, cylinder.cloud, 6, options, 11);
  ASSERT_EQ(grasps.size(), 6U);
  expect_valid_automatic_grasps(grasps, tree, options);
  // Diverse: no two grasps share both contacts.
  for (std::size_t a = 0; a < grasps.size(); ++a) {
    for (std::size_t b = a + 1; b < grasps.size(); ++b) {
      const double same = (grasps[a].c1 - grasps[b].c1).norm() + (grasps[a].c2 - grasps[b].c2).norm();
      const double swapped = (grasps[a].c1 - grasps[b].c2).norm() + (grasps[a].c2 - grasps[b].c1).norm();
      EXPECT_GT(std::min(same, swapped), 2.0);
    }
  }
}

TEST(AutomaticGrasps, DeterministicForASeed) {
  const LoadedObject box = sampled_object("box", make_box(40, 30, 50), 1.0);
  const AabbTree tree(box.mesh);
  const AutoGraspOptions options;
  const std::vector<Grasp> a = automatic_grasps(tree, box.cloud, 4, options, 5);
  const std::vector<Grasp> b = automatic_grasps(tree, box.cloud, 4, options, 5);
  const std::vector<Grasp> c = automatic_grasps(tree, box.cloud, 4, options, 6);
  ASSERT_EQ(a.size(), 4U);
  ASSERT_EQ(b.size(), 4U);
  expect_valid_automatic_grasps(a, tree, options);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].c1, b[i].c1);
    EXPECT_EQ(a[i].c2, b[i].c2);
    EXPECT_EQ(a[i].t, b[i].t);
    differs = differs || i >= c.size() || a[i].c1 != c[i].c1 || a[i].t != c[i].t;
  }
  EXPECT_TRUE(differs);
}

TEST(AutomaticGrasps, AcceptFilterAndImpossibleRange) {
  const LoadedObject sphere = sampled_object("sphere", make_sphere(22), 1.0);
  const AabbTree tree(sphere.mesh);
  AutoGraspOptions options;
  // Only grasps whose finger 1 is in the upper half.
  const std::vector<Grasp> upper =
      automatic_grasps(tree, sphere.cloud, 3, options, 2, [](const Grasp& g) { return g.c1.z() > 0; });
  ASSERT_EQ(upper.size(), 3U);
  for (const Grasp& g : upper) EXPECT_GT(g.c1.z(), 0.0);
  // A 44 mm sphere never fits a 30 mm gripper: no grasp, not an exception.
  options.max_opening_mm = 30;
  EXPECT_TRUE(automatic_grasps(tree, sphere.cloud, 3, options, 2).empty());
  options.min_opening_mm = 40;
  EXPECT_THROW_NAMING((void)automatic_grasps(tree, sphere.cloud, 3, options, 2), InvalidInput, "grasping",
                      "opening range", "min_opening_mm");
}

}  // namespace
}  // namespace tipforge
