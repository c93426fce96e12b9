#include "tipforge/contact/contacts.hpp"

#include "contact_test_support.hpp"
#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/contact/difference.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <string>

namespace tipforge {
namespace {

using testing::grasp_spec;
using testing::sampled_object;

TEST(LoadObject, BuildsATrainingShapeAndSamplesIt) {
  ObjectSpec spec;
  spec.name = "b";
  spec.shape = "box";
  SamplingOptions sampling;
  sampling.spacing_mm = 1.0;
  const LoadedObject object = load_object(spec, sampling);
  EXPECT_NEAR(surface_area(object.mesh), 2 * (40 * 30 + 40 * 50 + 30 * 50), 1.0);
  EXPECT_GT(object.cloud.size(), 9000U);
  EXPECT_EQ(object.cloud.normals.size(), object.cloud.size());
  const LoadedObject again = load_object(spec, sampling);
  EXPECT_EQ(object.cloud.points, again.cloud.points);
}

TEST(LoadObject, AScaledTrainingShapeIsScaledAboutItsCentre) {
  ObjectSpec spec;
  spec.name = "c";
  spec.shape = "cylinder";  // r 20 mm, h 50 mm
  spec.scale_to_mm = 0.75;
  SamplingOptions sampling;
  sampling.spacing_mm = 1.0;
  const LoadedObject object = load_object(spec, sampling);
  const Eigen::AlignedBox3d box = bounding_box(object.mesh);
  EXPECT_NEAR(box.max().x(), 15.0, 0.01);
  EXPECT_NEAR(box.min().x(), -15.0, 0.01);
  EXPECT_NEAR(box.max().z(), 18.75, 0.01);
  EXPECT_NEAR(box.min().z(), -18.75, 0.01);
}

TEST(LoadObject, AMeshWhoseSizeLooksWrongForItsUnitIsAWarningNamingTheLikelyUnit) {
  // A 40 x 30 x 50 mm box stored in mm but declared in metres: 50 m long, likely mm.
  const std::filesystem::path path = ::tipforge::testing::fresh_temp_dir() / "crate.stl";
  write_stl(path, make_box(40, 30, 50));
  ObjectSpec spec;
  spec.name = "crate";
  spec.mesh = path;
  spec.unit = "m";
  spec.scale_to_mm = 1000.0;
  spec.where = {"job.yaml", 6, "objects[1]"};
  SamplingOptions sampling;
  sampling.spacing_mm = 500.0;
  testing::LogCapture log;
  (void)load_object(spec, sampling);
  ASSERT_EQ(log.warnings.size(), 1u);
  for (const char* part : {"job.yaml:6", "crate", "set objects[1].unit to mm", "likely mm"}) {
    EXPECT_NE(log.warnings[0].find(part), std::string::npos) << part << " missing from " << log.warnings[0];
  }
  testing::LogCapture quiet;
  spec.unit = "mm";
  spec.scale_to_mm = 1.0;
  sampling.spacing_mm = 2.0;
  (void)load_object(spec, sampling);
  EXPECT_TRUE(quiet.warnings.empty());
}

TEST(LoadObject, BadSpecsNameTheObject) {
  ObjectSpec spec;
  spec.name = "mystery";
  EXPECT_THROW_NAMING((void)load_object(spec, {}), InvalidInput, "mystery");  // neither mesh nor shape
  spec.shape = "dodecahedron";
  try {
    (void)load_object(spec, {});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("mystery"), std::string::npos) << error.what();
  }
}

TEST(ObjectSampling, SeedDependsOnJobSeedAndName) {
  Job job;
  job.seed = 3;
  job.fingertip.sampling_mm = 0.7;
  ObjectSpec a;
  a.name = "a";
  ObjectSpec b;
  b.name = "b";
  const SamplingOptions sa = object_sampling_options(job, a);
  EXPECT_EQ(sa.spacing_mm, 0.7);
  EXPECT_NE(sa.seed, object_sampling_options(job, b).seed);
  job.seed = 4;
  EXPECT_NE(sa.seed, object_sampling_options(job, a).seed);
}

TEST(ContactOptionsFromJob, CopiesTheSections) {
  Job job;
  job.seed = 99;
  job.fingertip.width_mm = 12;
  job.fingertip.length_mm = 18;
  job.fingertip.depth_mm = 8;
  job.grasping.min_area_points = 77;
  job.grasping.snap_limit_mm = 3;
  job.grasping.max_opening_mm = 60;
  const ContactOptions options = contact_options_from_job(job);
  EXPECT_EQ(options.pad.width_mm, 12);
  EXPECT_EQ(options.pad.length_mm, 18);
  EXPECT_EQ(options.pad.depth_mm, 8);
  EXPECT_EQ(options.min_area_points, 77);
  EXPECT_EQ(options.snap.limit_mm, 3);
  EXPECT_EQ(options.automatic.max_opening_mm, 60);
  EXPECT_EQ(options.seed, 99U);
}

TEST(ExtractContactAreas, TwoAreasPerExplicitGraspInOrder) {
  LoadedObject box = sampled_object("box", make_box(40, 30, 50));
  box.spec.grasps = {grasp_spec({-20, 0, 0}, {20, 0, 0}, {0, 0, 1}, "flat"),
                     grasp_spec({-20, -15, 0}, {20, 15, 0}, {0, 0, 1}, "edge")};
  const ContactSet set = extract_contact_areas({box}, ContactOptions{});
  ASSERT_EQ(set.objects.size(), 1U);
  ASSERT_EQ(set.objects[0].grasps.size(), 2U);
  ASSERT_EQ(set.areas.size(), 4U);
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_EQ(set.areas[a].object, "box");
    EXPECT_EQ(set.areas[a].grasp_index, a / 2);
    EXPECT_EQ(set.areas[a].finger, static_cast<int>(a % 2) + 1);
    EXPECT_EQ(set.areas[a].label, a < 2 ? "flat" : "edge");
  }
  const Eigen::MatrixXd d = difference_matrix(set.areas);
  EXPECT_LT(d(0, 1), 1e-6);  // flat vs flat
  EXPECT_GT(d(0, 2), 1.0);   // flat vs edge
}

TEST(ExtractContactAreas, TooFewPointsNamesObjectAndGrasp) {
  LoadedObject box = sampled_object("brick", make_box(40, 30, 50), 2.0);  // 0.25 points per mm²
  box.spec.grasps = {grasp_spec({-20, 0, 0}, {20, 0, 0}, {0, 0, 1})};
  ContactOptions options;
  options.min_area_points = 200;  // a 15 × 20 mm face holds about 75
  try {
    (void)extract_contact_areas({box}, options);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("brick"), std::string::npos) << message;
    EXPECT_NE(message.find("grasps[0]"), std::string::npos) << message;
  }
  options.min_area_points = 50;
  EXPECT_EQ(extract_contact_areas({box}, options).areas.size(), 2U);
}

TEST(ExtractContactAreas, AutomaticGraspsWhenNoneAreGiven) {
  LoadedObject cylinder = sampled_object("can", make_cylinder(20, 50), 1.0);
  LoadedObject sphere = sampled_object("ball", make_sphere(22), 1.0);
  sphere.spec.auto_grasps = 3;
  sphere.spec.grasps = {grasp_spec({-22, 0, 0}, {22, 0, 0}, {0, 0, 1}, "curved")};
  ContactOptions options;
  options.min_area_points = 40;
  const ContactSet set = extract_contact_areas({cylinder, sphere}, options);
  ASSERT_EQ(set.objects.size(), 2U);
  EXPECT_EQ(static_cast<int>(set.objects[0].grasps.size()), options.default_auto_grasps);
  ASSERT_EQ(set.objects[1].grasps.size(), 4U);
  EXPECT_FALSE(set.objects[1].grasps[0].automatic);
  EXPECT_TRUE(set.objects[1].grasps[3].automatic);
  EXPECT_EQ(set.areas.size(), 2 * (set.objects[0].grasps.size() + 4));
  for (const ContactArea& area : set.areas) EXPECT_GE(area.size(), 40U);
  // Deterministic for the seed.
  const ContactSet again = extract_contact_areas({cylinder, sphere}, options);
  ASSERT_EQ(again.areas.size(), set.areas.size());
  for (std::size_t a = 0; a < set.areas.size(); ++a) EXPECT_EQ(again.areas[a].points, set.areas[a].points);
}

TEST(ExtractContactAreas, NoQualifyingAutomaticGraspIsAWarning) {
  LoadedObject sphere = sampled_object("ball", make_sphere(22), 1.0);
  LoadedObject box = sampled_object("box", make_box(40, 30, 50), 1.0);
  box.spec.grasps = {grasp_spec({-20, 0, 0}, {20, 0, 0}, {0, 0, 1})};
  ContactOptions options;
  options.automatic.max_opening_mm = 20;  // the 44 mm sphere never fits
  testing::LogCapture log;
  const ContactSet set = extract_contact_areas({sphere, box}, options);
  ASSERT_EQ(set.objects.size(), 2U);
  EXPECT_TRUE(set.objects[0].grasps.empty());
  EXPECT_EQ(set.areas.size(), 2U);
  ASSERT_FALSE(log.warnings.empty());
  EXPECT_NE(log.warnings[0].find("ball"), std::string::npos) << log.warnings[0];
}

TEST(ExtractContactAreas, DuplicateNamesAreRejected) {
  LoadedObject a = sampled_object("same", make_box(20, 20, 20), 1.0);
  a.spec.grasps = {grasp_spec({-10, 0, 0}, {10, 0, 0}, {0, 0, 1})};
  EXPECT_THROW_NAMING((void)extract_contact_areas({a, a}, ContactOptions{}), InvalidInput, "objects 'same'",
                      "unique names");
}

TEST(ExtractContactAreas, InvariantUnderARigidMotionOfObjectAndGrasp) {
  LoadedObject box = sampled_object("box", make_box(40, 30, 50));
  box.spec.grasps = {grasp_spec({-20, -15, 0}, {20, 15, 0}, {0, 0, 1}, "edge"),
                     grasp_spec({-20, -15, -25}, {20, 15, 25}, {1, -1, 0}, "corner")};
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d translation(-50, 20, 300);
  LoadedObject moved = box;
  transform_mesh(moved.mesh, rotation, translation);
  for (std::size_t i = 0; i < moved.cloud.size(); ++i) {
    moved.cloud.points[i] = rotation * box.cloud.points[i] + translation;
    moved.cloud.normals[i] = rotation * box.cloud.normals[i];
  }
  for (GraspSpec& g : moved.spec.grasps) {
    g.c1 = rotation * g.c1 + translation;
    g.c2 = rotation * g.c2 + translation;
    g.t = rotation * g.t;
  }
  const ContactSet a = extract_contact_areas({box}, ContactOptions{});
  const ContactSet b = extract_contact_areas({moved}, ContactOptions{});
  ASSERT_EQ(a.areas.size(), 4U);
  ASSERT_EQ(b.areas.size(), 4U);
  const Eigen::MatrixXd da = difference_matrix(a.areas);
  const Eigen::MatrixXd db = difference_matrix(b.areas);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(static_cast<double>(a.areas[k].size()), static_cast<double>(b.areas[k].size()), 3.0);
  }
  EXPECT_NEAR((da - db).cwiseAbs().maxCoeff(), 0.0, 1e-3 * std::max(1.0, da.maxCoeff()));
}

}  // namespace
}  // namespace tipforge
