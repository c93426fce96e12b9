#include "tipforge/io/job.hpp"

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <initializer_list>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

// Writes `text` as job.yaml (and a dummy mesh file meshes/part.stl beside it) in a fresh folder.
fs::path write_job(const std::string& text) {
  const fs::path dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "meshes" / "part.stl", "solid part\nendsolid part\n");
  write_text_file_atomically(dir / "job.yaml", text);
  return dir / "job.yaml";
}

// load_job must throw InvalidInput whose message contains every fragment.
void expect_invalid(const std::string& text, std::initializer_list<std::string> fragments) {
  const fs::path job = write_job(text);
  std::vector<std::string> expected{job.string()};
  expected.insert(expected.end(), fragments.begin(), fragments.end());
  EXPECT_TRUE(testing::throws_naming<InvalidInput>([&] { (void)load_job(job, training_shape_names()); }, "InvalidInput",
                                                   expected))
      << "for:\n"
      << text;
}

const char* const valid_job = R"(tipforge_job: 1
seed: 42
objects:
  - shape: box
    grasps:
      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1], label: faces}
      - c1: [-20, -15, 25]
        c2: [20, -15, 25]
        t: [0, 1, 1]
  - name: part
    mesh: meshes/part.stl
    unit: cm
    auto: 12
fingertip:
  width: 14
  length: 22.5
  depth: 8
  sampling: 0.4
  blue_noise: true
grasping:
  min_opening: 20
  max_opening: 60
  antipodal_tolerance: 0.25
  snap_warning: 0.5
  snap_limit: 3
  min_area_points: 40
cluster:
  k_max: 5
  k: 3
  search: uniform_cost
  node_limit: 1000000
  time_limit: 30
  gap: 0.01
)";

TEST(Job, ValidJobRoundTrip) {
  const fs::path path = write_job(valid_job);
  const Job job = load_job(path, training_shape_names());
  EXPECT_EQ(job.version, 1);
  EXPECT_EQ(job.seed, 42u);
  EXPECT_TRUE(job.path.is_absolute());
  ASSERT_EQ(job.objects.size(), 2u);

  const ObjectSpec& box = job.objects[0];
  EXPECT_EQ(box.name, "box");  // defaults to the shape name
  EXPECT_EQ(box.shape, "box");
  EXPECT_TRUE(box.mesh.empty());
  EXPECT_DOUBLE_EQ(box.scale_to_mm, 1.0);
  EXPECT_FALSE(box.auto_grasps.has_value());
  EXPECT_EQ(box.where.line, 4);
  EXPECT_EQ(box.where.key, "objects[0]");
  ASSERT_EQ(box.grasps.size(), 2u);
  EXPECT_TRUE(box.grasps[0].c1.isApprox(Eigen::Vector3d(-20, 0, 0)));
  EXPECT_TRUE(box.grasps[0].c2.isApprox(Eigen::Vector3d(20, 0, 0)));
  EXPECT_TRUE(box.grasps[0].t.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_EQ(box.grasps[0].label, "faces");
  EXPECT_EQ(box.grasps[0].where.line, 6);
  EXPECT_EQ(box.grasps[1].where.line, 7);
  EXPECT_EQ(box.grasps[1].where.key, "objects[0].grasps[1]");
  EXPECT_TRUE(box.grasps[1].t.isApprox(Eigen::Vector3d(0, 1, 1)));
  EXPECT_TRUE(box.grasps[1].label.empty());

  const ObjectSpec& part = job.objects[1];
  EXPECT_EQ(part.name, "part");
  EXPECT_TRUE(part.mesh.is_absolute());
  EXPECT_TRUE(fs::equivalent(part.mesh, path.parent_path() / "meshes" / "part.stl"));
  EXPECT_EQ(part.unit, "cm");
  EXPECT_DOUBLE_EQ(part.scale_to_mm, 10.0);
  ASSERT_TRUE(part.auto_grasps.has_value());
  EXPECT_EQ(*part.auto_grasps, 12);

  EXPECT_DOUBLE_EQ(job.fingertip.width_mm, 14);
  EXPECT_DOUBLE_EQ(job.fingertip.length_mm, 22.5);
  EXPECT_DOUBLE_EQ(job.fingertip.depth_mm, 8);
  EXPECT_DOUBLE_EQ(job.fingertip.sampling_mm, 0.4);
  EXPECT_TRUE(job.fingertip.blue_noise);
  EXPECT_DOUBLE_EQ(job.grasping.min_opening_mm, 20);
  EXPECT_DOUBLE_EQ(job.grasping.max_opening_mm, 60);
  EXPECT_DOUBLE_EQ(job.grasping.antipodal_tolerance, 0.25);
  EXPECT_DOUBLE_EQ(job.grasping.snap_warning_mm, 0.5);
  EXPECT_DOUBLE_EQ(job.grasping.snap_limit_mm, 3);
  EXPECT_EQ(job.grasping.min_area_points, 40);
  EXPECT_EQ(job.cluster.k_max, 5);
  ASSERT_TRUE(job.cluster.k.has_value());
  EXPECT_EQ(*job.cluster.k, 3);
  EXPECT_EQ(job.cluster.search, "uniform_cost");
  ASSERT_TRUE(job.cluster.node_limit.has_value());
  EXPECT_EQ(*job.cluster.node_limit, 1000000);
  ASSERT_TRUE(job.cluster.time_limit_s.has_value());
  EXPECT_DOUBLE_EQ(*job.cluster.time_limit_s, 30);
  ASSERT_TRUE(job.cluster.gap.has_value());
  EXPECT_DOUBLE_EQ(*job.cluster.gap, 0.01);

  // The hash is 16 hex digits of the bytes: equal for the same bytes, different after an edit.
  ASSERT_EQ(job.hash.size(), 16u);
  EXPECT_EQ(job.hash.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(load_job(path).hash, job.hash);
  write_text_file_atomically(path, std::string(valid_job) + "# comment\n");
  EXPECT_NE(load_job(path).hash, job.hash);
}

TEST(Job, DefaultsWhenSectionsAreAbsent) {
  const Job job = load_job(write_job("tipforge_job: 1\nobjects:\n  - shape: sphere\nfingertip:\n"));
  const FingertipSpec fingertip;
  const GraspingSpec grasping;
  const ClusterSpec cluster;
  EXPECT_EQ(job.seed, 1u);
  EXPECT_EQ(job.objects.at(0).unit, "mm");
  EXPECT_DOUBLE_EQ(job.fingertip.width_mm, fingertip.width_mm);
  EXPECT_DOUBLE_EQ(job.fingertip.sampling_mm, fingertip.sampling_mm);
  EXPECT_DOUBLE_EQ(job.grasping.max_opening_mm, grasping.max_opening_mm);
  EXPECT_EQ(job.cluster.k_max, cluster.k_max);
  EXPECT_FALSE(job.cluster.k.has_value());
  EXPECT_EQ(job.cluster.search, "automatic");
}

TEST(Job, ExampleShapesJobLoads) {
  const Job job = load_job(testing::source_dir() / "examples" / "shapes" / "job.yaml", training_shape_names());
  ASSERT_EQ(job.objects.size(), training_shape_names().size());
  for (std::size_t k = 0; k < job.objects.size(); ++k) EXPECT_EQ(job.objects[k].shape, training_shape_names()[k]);
}

TEST(Job, UnknownKeyNamesLineAndSuggests) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\nfingertip:\n  widht: 12\n",
                 {":5:", "fingertip.widht", "unknown key", "did you mean 'width'"});
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - {c1: [0, 0, 0], c2: [30, 0, 0], c3: 1}\n",
      {":5:", "objects[0].grasps[0].c3", "unknown key"});
  expect_invalid("tipforge_job: 1\nobject:\n  - shape: box\n", {":2:", "object", "did you mean 'objects'"});
}

TEST(Job, WrongTypeNamesKey) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\nfingertip:\n  width: wide\n",
                 {":5:", "fingertip.width", "positive number (mm)", "'wide'"});
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - c1: [1, 2]\n        c2: [30, 0, 0]\n"
      "        t: [0, 0, 1]\n",
      {":5:", "objects[0].grasps[0].c1", "3 finite numbers"});
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - c1: [1, .nan, 0]\n"
      "        c2: [30, 0, 0]\n        t: [0, 0, 1]\n",
      {":5:", "objects[0].grasps[0].c1[1]", "finite number"});
  expect_invalid("tipforge_job: 1\nobjects: {shape: box}\n", {":2:", "objects", "list"});
  expect_invalid("tipforge_job: 1\nseed: -3\nobjects:\n  - shape: box\n", {":2:", "seed", "whole number"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\ncluster:\n  k_max: 2.5\n", {":5:", "cluster.k_max"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\nfingertip:\n  blue_noise: maybe\n",
                 {":5:", "fingertip.blue_noise", "true or false"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\ncluster:\n  search: branch_bound\n",
                 {":5:", "cluster.search", "did you mean 'branch_and_bound'"});
}

TEST(Job, MissingRequiredKey) {
  expect_invalid("seed: 3\nobjects:\n  - shape: box\n", {":1:", "tipforge_job"});
  expect_invalid("tipforge_job: 1\n", {":1:", "'objects'"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - name: thing\n", {":3:", "objects[0]", "'mesh'", "'shape'"});
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - c1: [0, 0, 0]\n        t: [0, 0, 1]\n",
      {":5:", "objects[0].grasps[0]", "missing required key 'c2'"});
}

TEST(Job, BadVersion) {
  expect_invalid("tipforge_job: 2\nobjects:\n  - shape: box\n", {":1:", "tipforge_job", "version", "'2'"});
  expect_invalid("tipforge_job: one\nobjects:\n  - shape: box\n", {":1:", "tipforge_job"});
}

TEST(Job, DuplicateObjectNameAndDuplicateKey) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\n  - name: box\n    mesh: meshes/part.stl\n",
                 {":4:", "objects[1]", "duplicate object name 'box'", "line 3"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\nfingertip:\n  width: 10\n  width: 12\n",
                 {":6:", "fingertip.width", "duplicate key"});
}

TEST(Job, NonexistentMeshPathIsNamed) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - mesh: meshes/missing.obj\n",
                 {":3:", "objects[0].mesh", "missing.obj", "does not exist"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - mesh: meshes\n", {":3:", "objects[0].mesh", "folder"});
}

TEST(Job, BadUnit) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - mesh: meshes/part.stl\n    unit: furlong\n",
                 {":4:", "objects[0].unit", "'furlong'", "m, cm, mm"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - mesh: meshes/part.stl\n    unit: -2\n", {":4:", "objects[0].unit"});
  // A numeric unit is a scale to mm.
  const Job job = load_job(write_job("tipforge_job: 1\nobjects:\n  - mesh: meshes/part.stl\n    unit: 25.4\n"));
  EXPECT_DOUBLE_EQ(job.objects.at(0).scale_to_mm, 25.4);
  EXPECT_EQ(job.objects.at(0).name, "part");  // defaults to the mesh file's stem
}

TEST(Job, ShapeScale) {
  // A scaled shape keeps its grasps in the unscaled shape's millimetres, like a mesh unit.
  const Job job = load_job(write_job("tipforge_job: 1\nobjects:\n  - shape: cylinder\n    scale: 0.75\n    grasps:\n"
                                     "      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1]}\n"),
                           training_shape_names());
  EXPECT_DOUBLE_EQ(job.objects.at(0).scale_to_mm, 0.75);
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\n    scale: 0\n", {":4:", "objects[0].scale", "0.01"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - mesh: meshes/part.stl\n    scale: 2\n",
                 {":4:", "objects[0].scale", "built-in shapes only"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\n    unit: cm\n", {":4:", "objects[0].unit", "give scale"});
  // The opening is checked on the scaled shape: 40 mm across the cylinder at scale 2 is 80 mm.
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: cylinder\n    scale: 2\n    grasps:\n"
      "      - {c1: [-20, 0, 0], c2: [20, 0, 0], t: [0, 0, 1]}\ngrasping:\n  max_opening: 60\n",
      {"objects[0].grasps[0]", "80 mm"});
}

TEST(Job, BadValues) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\ngrasping:\n  min_opening: 50\n  max_opening: 40\n",
                 {":6:", "grasping.max_opening", "min_opening < max_opening"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\ncluster:\n  k_max: 3\n  k: 4\n",
                 {":6:", "cluster.k", "k_max"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\nfingertip:\n  depth: 0\n", {":5:", "fingertip.depth"});
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - c1: [-20, 0, 0]\n        c2: [20, 0, 0]\n"
      "        t: [0, 0, 0]\n",
      {":7:", "objects[0].grasps[0].t", "non-zero"});
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - c1: [-20, 0, 0]\n        c2: [20, 0, 0]\n"
      "        t: [1, 0, 0]\n",
      {":7:", "objects[0].grasps[0].t", "parallel"});
  // Opening 400 mm (a mesh in cm read as mm would give this) is outside the gripper range.
  expect_invalid(
      "tipforge_job: 1\nobjects:\n  - shape: box\n    grasps:\n      - c1: [-200, 0, 0]\n"
      "        c2: [200, 0, 0]\n        t: [0, 0, 1]\n",
      {":5:", "objects[0].grasps[0]", "400 mm", "max_opening"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: dodecahedron\n",
                 {":3:", "objects[0].shape", "dodecahedron", "box"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\n    mesh: meshes/part.stl\n", {"objects[0]", "not both"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - name: my part\n    mesh: meshes/part.stl\n",
                 {":3:", "objects[0].name"});
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: box\n    unit: m\n", {":4:", "objects[0].unit", "mm"});
  expect_invalid("tipforge_job: 1\nobjects: []\n", {":2:", "objects", "at least one"});
}

TEST(Job, InvalidYamlAndUnreadableFile) {
  expect_invalid("tipforge_job: 1\nobjects:\n  - shape: [box\n", {"not valid YAML"});
  expect_invalid("- just\n- a list\n", {":1:", "tipforge_job"});
  EXPECT_THROW_NAMING((void)load_job(testing::fresh_temp_dir() / "absent.yaml"), IoError, "absent.yaml",
                      "file not found");
}

TEST(Job, FormatLocation) {
  EXPECT_EQ(format_location({"a/job.yaml", 12, "objects[2].grasps[0]"}), "a/job.yaml:12: objects[2].grasps[0]");
  EXPECT_EQ(format_location({"job.yaml", 0, ""}), "job.yaml");
}

}  // namespace
}  // namespace tipforge

namespace tipforge {
namespace {

std::filesystem::path write_job_text(const std::filesystem::path& dir, const std::string& text) {
  const auto path = dir / "job.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(JobFitSolidSections, ParsedWithDefaultsAndOverrides) {
  const auto dir = testing::fresh_temp_dir();
  const Job defaults = load_job(write_job_text(dir, "tipforge_job: 1\nobjects:\n  - shape: box\n"));
  EXPECT_EQ(defaults.fit.parameterisation, "height_field");
  EXPECT_FALSE(defaults.fit.falloff);
  EXPECT_FALSE(defaults.fit.falloff_mm);
  EXPECT_DOUBLE_EQ(defaults.solid.resolution_mm, 0.2);
  EXPECT_EQ(defaults.solid.mount, "baxter_electric");
  EXPECT_DOUBLE_EQ(defaults.solid.density_kg_m3, 1210.0);

  const Job job = load_job(write_job_text(dir,
                                          "tipforge_job: 1\nobjects:\n  - shape: box\n"
                                          "fit:\n  parameterisation: paper\n  resolution: 0.5\n"
                                          "  falloff: surface\n  falloff_mm: 2.5\n"
                                          "solid:\n  resolution: 0.3\n  thin_wall: fail\n  density: 1100\n"
                                          "  overrides:\n    slot.clearance: -0.1\n"));
  EXPECT_EQ(job.fit.parameterisation, "paper");
  EXPECT_DOUBLE_EQ(job.fit.resolution_mm, 0.5);
  EXPECT_EQ(job.fit.falloff.value_or(""), "surface");
  EXPECT_DOUBLE_EQ(job.fit.falloff_mm.value_or(0), 2.5);
  EXPECT_EQ(job.solid.thin_wall, "fail");
  EXPECT_DOUBLE_EQ(job.solid.density_kg_m3, 1100.0);
  ASSERT_EQ(job.solid.mount_overrides.size(), 1u);
  EXPECT_EQ(job.solid.mount_overrides[0].first, "slot.clearance");
  EXPECT_EQ(job.solid.mount_overrides[0].second, "-0.1");
}

TEST(JobFitSolidSections, BadValuesNameTheKey) {
  const auto dir = testing::fresh_temp_dir();
  const auto expect_error = [&](const std::string& text, const std::string& key) {
    EXPECT_THROW_NAMING((void)load_job(write_job_text(dir, "tipforge_job: 1\nobjects:\n  - shape: box\n" + text)),
                        InvalidInput, key);
  };
  expect_error("fit:\n  parameterisation: spline\n", "fit.parameterisation");
  expect_error("fit:\n  resolutoin: 0.2\n", "fit.resolutoin");
  expect_error("fit:\n  falloff: ramp\n", "fit.falloff");
  expect_error("fit:\n  falloff_mm: 0\n", "fit.falloff_mm");
  expect_error("fit:\n  falloff_mm: 500\n", "fit.falloff_mm");
  expect_error("solid:\n  resolution: 0.001\n", "solid.resolution");
  expect_error("solid:\n  mount: missing.yaml\n", "solid.mount");
  expect_error("solid:\n  overrides: 3\n", "solid.overrides");
  expect_error("solid:\n  density: 1.2\n", "solid.density");
  expect_error("cluster:\n  gap: 1.5\n", "cluster.gap");
  expect_error("cluster:\n  gap: -0.1\n", "cluster.gap");
}

}  // namespace
}  // namespace tipforge
