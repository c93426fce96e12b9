#include "tipforge/io/grasps_file.hpp"

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/job.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

GraspsFileSpec spec_for(const fs::path& path, const std::string& unit = "") {
  GraspsFileSpec spec;
  spec.path = path;
  spec.unit = unit;
  spec.scale_to_mm = unit.empty() ? 0.0 : (unit == "m" ? 1000.0 : unit == "cm" ? 10.0 : 1.0);
  spec.where = {"job.yaml", 7, "objects[0].grasps_file"};
  return spec;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path path = testing::fresh_temp_dir() / name;
  write_text_file_atomically(path, text);
  return path;
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tolerance = 1e-9) {
  EXPECT_LT((a - b).norm(), tolerance) << a.transpose() << " vs " << b.transpose();
}

TEST(GraspsFile, CsvContactRowsWithCommentsQuotesAndAnyColumnOrder) {
  const fs::path path = write("g.csv",
                              "# exported by hand\n"
                              "label,c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz\n"
                              "\n"
                              "\"faces, wide\",-20,0,0,20,0,0,0,0,1\r\n"
                              "edge, -20 , -15, 25, 20, -15, 25, 0, 1, 1\n");
  const std::vector<GraspSpec> grasps = read_grasps_file(spec_for(path), 1.0);
  ASSERT_EQ(grasps.size(), 2u);
  expect_near(grasps[0].c1, {-20, 0, 0});
  expect_near(grasps[0].c2, {20, 0, 0});
  expect_near(grasps[0].t, {0, 0, 1});
  EXPECT_EQ(grasps[0].label, "faces, wide");
  EXPECT_EQ(grasps[1].label, "edge");
  expect_near(grasps[1].c1, {-20, -15, 25});
  EXPECT_EQ(grasps[1].where.line, 5);
  EXPECT_EQ(grasps[1].where.file, path);
  EXPECT_FALSE(grasps[0].contacts_on_line);
}

TEST(GraspsFile, UnitConvertsIntoTheObjectsMeshUnit) {
  const fs::path path = write("g.csv", "c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz\n-0.02,0,0,0.02,0,0,0,0,1\n");
  // rows in m, object in mm: ×1000; object in cm: ×100
  expect_near(read_grasps_file(spec_for(path, "m"), 1.0)[0].c2, {20, 0, 0});
  expect_near(read_grasps_file(spec_for(path, "m"), 10.0)[0].c2, {2, 0, 0});
  // no unit: the object's own
  expect_near(read_grasps_file(spec_for(path), 1000.0)[0].c2, {0.02, 0, 0});
}

TEST(GraspsFile, PoseRowsUseTheConventionAndWidth) {
  // Pose: rotation 90° about z (P's x → object y, P's y → -x), origin at (1, 2, 3) m.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::ostringstream csv;
  csv.precision(17);
  csv << "m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,m33,width,label\n";
  const double t[3] = {1, 2, 3};
  for (int i = 0; i < 3; ++i) csv << r(i, 0) << "," << r(i, 1) << "," << r(i, 2) << "," << t[i] << ",";
  csv << "0,0,0,1,0.04,p\n";
  const fs::path path = write("g.csv", csv.str());

  // tipforge's G: closing y, approach z, contact centre at the origin.
  GraspsFileSpec spec = spec_for(path, "m");
  std::vector<GraspSpec> grasps = read_grasps_file(spec, 1.0);
  ASSERT_EQ(grasps.size(), 1u);
  expect_near(grasps[0].c1, Eigen::Vector3d(1000 + 20, 2000, 3000), 1e-6);  // centre - 20 mm along R·y = -x
  expect_near(grasps[0].c2, Eigen::Vector3d(1000 - 20, 2000, 3000), 1e-6);
  expect_near(grasps[0].t, {0, 0, 1}, 1e-12);
  EXPECT_EQ(grasps[0].label, "p");

  // A Franka-like convention: closing x, contacts 0.1 m out along z.
  spec.pose.closing = Eigen::Vector3d::UnitX();
  spec.pose.contact_centre = {0, 0, 0.1};
  grasps = read_grasps_file(spec, 1.0);
  expect_near(grasps[0].c1, Eigen::Vector3d(1000, 2000 - 20, 3100), 1e-6);
  expect_near(grasps[0].c2, Eigen::Vector3d(1000, 2000 + 20, 3100), 1e-6);
}

TEST(GraspsFile, PoseWithoutWidthLeavesTheContactsToTheMesh) {
  const fs::path path = write("g.json", R"({"unit": "mm", "grasps": [
      {"pose": [[1,0,0,5],[0,1,0,6],[0,0,1,7],[0,0,0,1]], "label": "cast"},
      {"pose": [1,0,0,5, 0,1,0,6, 0,0,1,7, 0,0,0,1], "width": 30}]})");
  const std::vector<GraspSpec> grasps = read_grasps_file(spec_for(path), 1.0);
  ASSERT_EQ(grasps.size(), 2u);
  EXPECT_TRUE(grasps[0].contacts_on_line);
  expect_near(0.5 * (grasps[0].c1 + grasps[0].c2), {5, 6, 7});
  expect_near((grasps[0].c2 - grasps[0].c1).normalized(), {0, 1, 0});
  EXPECT_EQ(grasps[0].label, "cast");
  EXPECT_FALSE(grasps[1].contacts_on_line);
  expect_near(grasps[1].c1, {5, -9, 7});
  expect_near(grasps[1].c2, {5, 21, 7});
}

TEST(GraspsFile, JsonContactRowsAndAPlainList) {
  const fs::path path = write("g.json", R"([{"c1": [-20, 0, 0], "c2": [20, 0, 0], "t": [0, 0, 2], "label": "a"}])");
  const std::vector<GraspSpec> grasps = read_grasps_file(spec_for(path), 1.0);
  ASSERT_EQ(grasps.size(), 1u);
  expect_near(grasps[0].t, {0, 0, 2});
  EXPECT_EQ(grasps[0].label, "a");
}

TEST(GraspsFile, CsvErrorsNameFileLineRowAndField) {
  const auto fails = [](const std::string& text, std::initializer_list<std::string> fragments) {
    const fs::path path = write("bad.csv", text);
    std::vector<std::string> expected{path.string()};
    expected.insert(expected.end(), fragments.begin(), fragments.end());
    EXPECT_TRUE(testing::throws_naming<InvalidInput>([&] { (void)read_grasps_file(spec_for(path), 1.0); },
                                                     "InvalidInput", expected))
        << text;
  };
  const std::string header = "c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz\n";
  fails(header + "0,0,0,1,0,0,0,0,1\n-20,0,abc,20,0,0,0,0,1\n", {":3: row 2: c1z:", "finite number", "'abc'"});
  fails(header + "-20,0,0,20,0,0,0,0\n", {":2: row 1", "8 fields", "9 columns"});
  fails("c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tzz\n", {":1: column 9", "unknown column 'tzz'", "did you mean 'tz'"});
  fails("c1x,c1y,c1z,c2x,c2y,c2z,tx,ty\n", {":1: header", "missing column 'tz'"});
  fails("c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz,m00\n", {"mixes"});
  fails(header + "1,0,0,1,0,0,0,0,1\n", {"row 1: c2:", "different from c1"});
  fails(header + "-1,0,0,1,0,0,2,0,0\n", {"row 1: t:", "not parallel"});
  fails(header, {"no grasp rows"});
  fails("# only a comment\n", {"no header"});
  fails(header + "\"unclosed,0,0,1,0,0,0,0,1\n", {":2", "quoted field"});
  std::string pose = "m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,width\n";
  fails(pose + "2,0,0,0,0,1,0,0,0,0,1,0,10\n", {"row 1: m00 ... m22", "rotation"});
  fails(pose + "1,0,0,0,0,1,0,0,0,0,-1,0,10\n", {"row 1: m00 ... m22", "det"});
  fails(pose + "1,0,0,0,0,1,0,0,0,0,1,0,-5\n", {"row 1: width", "positive"});
  fails("m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,m33\n1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1\n",
        {"m30 ... m33", "0 0 0 1"});
  std::string many = header;
  for (int i = 0; i <= max_grasps_file_rows; ++i) many += "-20,0,0,20,0,0,0,0,1\n";
  fails(many, {"row 251", "more than 250 rows"});
}

TEST(GraspsFile, JsonErrorsNameFileRowAndField) {
  const auto fails = [](const std::string& text, std::initializer_list<std::string> fragments,
                        const std::string& unit = "") {
    const fs::path path = write("bad.json", text);
    std::vector<std::string> expected{path.string()};
    expected.insert(expected.end(), fragments.begin(), fragments.end());
    EXPECT_TRUE(testing::throws_naming<InvalidInput>([&] { (void)read_grasps_file(spec_for(path, unit), 1.0); },
                                                     "InvalidInput", expected))
        << text;
  };
  fails("[{\"c1\": [0, 0], \"c2\": [1, 0, 0], \"t\": [0, 0, 1]}]", {"grasps[0]: c1:", "[x, y, z]"});
  fails("[{}, {\"c1\": [0, 0, 0], \"c2\": [1, 0, \"z\"], \"t\": [0, 0, 1]}]", {"grasps[0]", "missing key 'c1'"});
  fails("[{\"c1\": [0, 0, 0], \"c2\": [1, 0, \"z\"], \"t\": [0, 0, 1]}]", {"grasps[0]: c2[2]:", "finite number"});
  fails("[{\"pose\": [[1, 0, 0, 0], [0, 1, 0], [0, 0, 1, 0]], \"width\": 3}]", {"grasps[0]: pose[1]:", "row of 4"});
  fails("[{\"pose\": [[1, 0, 0, 0], [0, 1, 0, 0]], \"width\": 3}]", {"grasps[0]: pose:", "4x4"});
  fails("[{\"pos\": []}]", {"grasps[0]: pos:", "did you mean 'pose'"});
  fails("[{\"pose\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], \"c1\": [0,0,0]}]", {"both"});
  fails("{\"unit\": \"m\", \"grasp\": []}", {"grasp:", "did you mean 'grasps'"});
  fails("[1, 2", {"not valid JSON"});
  fails("{\"unit\": \"m\", \"grasps\": [{\"c1\": [0,0,0], \"c2\": [1,0,0], \"t\": [0,0,1]}]}", {"unit", "'mm'"}, "mm");
  fails("{\"unit\": \"furlong\", \"grasps\": [{\"c1\": [0,0,0], \"c2\": [1,0,0], \"t\": [0,0,1]}]}", {"furlong"});
}

TEST(GraspsFile, WrongExtensionAndMissingFile) {
  const fs::path path = write("g.txt", "c1x\n");
  EXPECT_THROW_NAMING((void)read_grasps_file(spec_for(path), 1.0), InvalidInput, "job.yaml:7", "objects[0].grasps_file",
                      ".csv or .json");
  EXPECT_THROW_NAMING((void)read_grasps_file(spec_for(path.parent_path() / "none.csv"), 1.0), IoError, "none.csv");
}

// ---- through the job file ------------------------------------------------------------------

fs::path write_job(const fs::path& dir, const std::string& objects) {
  write_text_file_atomically(dir / "job.yaml", "tipforge_job: 1\nobjects:\n" + objects);
  return dir / "job.yaml";
}

TEST(GraspsFile, JobObjectTakesAGraspsFileAfterItsGrasps) {
  const fs::path dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "grasps" / "box.csv",
                             "c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz,label\n-0.02,0,0,0.02,0,0,0,0,1,imported\n");
  const fs::path job = write_job(dir,
                                 "  - shape: box\n"
                                 "    grasps:\n"
                                 "      - {c1: [-20, 5, 0], c2: [20, 5, 0], t: [0, 0, 1]}\n"
                                 "    grasps_file: {path: grasps/box.csv, unit: m}\n");
  const Job loaded = load_job(job, training_shape_names());
  const ObjectSpec& box = loaded.objects.at(0);
  ASSERT_EQ(box.grasps.size(), 2u);
  EXPECT_EQ(box.grasps[1].label, "imported");
  expect_near(box.grasps[1].c2, {20, 0, 0}, 1e-9);
  EXPECT_EQ(box.grasps_file, (dir / "grasps" / "box.csv").lexically_normal());

  // The plain form: a path, rows in the object's unit.
  write_text_file_atomically(dir / "mm.csv", "c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz\n-20,0,0,20,0,0,0,0,1\n");
  const Job plain = load_job(write_job(dir, "  - shape: box\n    grasps_file: mm.csv\n"), training_shape_names());
  expect_near(plain.objects.at(0).grasps.at(0).c2, {20, 0, 0});
}

TEST(GraspsFile, JobErrorsNameTheJobOrTheRow) {
  const fs::path dir = testing::fresh_temp_dir();
  const auto fails = [&](const std::string& objects, std::initializer_list<std::string> fragments) {
    const fs::path job = write_job(dir, objects);
    EXPECT_TRUE(testing::throws_naming<InvalidInput>([&] { (void)load_job(job, training_shape_names()); },
                                                     "InvalidInput", fragments))
        << objects;
  };
  write_text_file_atomically(dir / "wide.csv", "c1x,c1y,c1z,c2x,c2y,c2z,tx,ty,tz\n-2,0,0,2,0,0,0,0,1\n");
  fails("  - shape: box\n    grasps_file: none.csv\n", {"job.yaml:4", "objects[0].grasps_file", "none.csv"});
  fails("  - shape: box\n    grasps_file: {path: wide.csv, unit: furlong}\n", {"grasps_file.unit", "furlong"});
  fails("  - shape: box\n    grasps_file: {path: wide.csv, pose: {closing: w}}\n", {"pose.closing", "x, y, z"});
  fails("  - shape: box\n    grasps_file: {path: wide.csv, pose: {closing: z}}\n", {"pose.closing", "different axes"});
  fails("  - shape: box\n    grasps_file: {paht: wide.csv}\n", {"paht", "did you mean 'path'"});
  // 4 mm opening in mm is outside the default 5 ... 80 mm: the message names the row and the unit.
  fails("  - shape: box\n    grasps_file: wide.csv\n", {"wide.csv:2: row 1", "opening", "unit"});
}

}  // namespace
}  // namespace tipforge
