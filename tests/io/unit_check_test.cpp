// unit_size_warning (a mesh whose size looks wrong for its unit) and 3MF read with its declared
// unit applied.

#include "tipforge/io/mesh_io.hpp"

#include "test_support.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>
#include <zip.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

TriangleMesh box_mm(double x, double y, double z) {
  return make_box(x, y, z, 2 * std::max({x, y, z}));  // few triangles whatever the size
}

TEST(UnitSizeWarning, YcbSizedObjectReadInTheWrongUnitNamesTheLikelyOne) {
  // A 190 mm object stored in metres and read as mm is 0.19 mm long: likely m.
  const std::string as_mm = unit_size_warning(box_mm(0.19, 0.07, 0.05), 1.0, "objects[0].unit");
  EXPECT_NE(as_mm.find("0.19 mm"), std::string::npos) << as_mm;
  EXPECT_NE(as_mm.find("likely m "), std::string::npos) << as_mm;
  EXPECT_NE(as_mm.find("190 mm"), std::string::npos) << as_mm;
  EXPECT_NE(as_mm.find("set objects[0].unit to m"), std::string::npos) << as_mm;
  // A 190 mm object stored in mm and read as metres is 190 m long: likely mm.
  const std::string as_m = unit_size_warning(box_mm(190000, 70000, 50000), 1000.0, "--unit");
  EXPECT_NE(as_m.find("likely mm"), std::string::npos) << as_m;
  EXPECT_NE(as_m.find("--unit"), std::string::npos) << as_m;
  // Stored in cm, read as m: 1.9 m is plausible, no warning (a unit warning cannot tell).
  EXPECT_TRUE(unit_size_warning(box_mm(1900, 700, 500), 1000.0, "--unit").empty());
}

TEST(UnitSizeWarning, PlausibleSizesAndEmptyMeshesGiveNone) {
  for (const double size : {plausible_object_min_mm, 40.0, 300.0, plausible_object_max_mm}) {
    EXPECT_TRUE(unit_size_warning(box_mm(size, size / 2, size / 3), 1.0, "--unit").empty()) << size;
  }
  EXPECT_TRUE(unit_size_warning(TriangleMesh{}, 1.0, "--unit").empty());
  // Nothing usual fits a 1e-6 mm speck: the warning says to check the file.
  const std::string speck = unit_size_warning(box_mm(1e-6, 1e-6, 1e-6), 1.0, "--unit");
  EXPECT_NE(speck.find("no usual unit"), std::string::npos) << speck;
}

/// Rewrites the model's unit attribute of a 3MF written by write_3mf.
void set_3mf_unit(const fs::path& path, const std::string& unit) {
  int code = 0;
  zip_t* archive = zip_open(path.c_str(), 0, &code);
  ASSERT_NE(archive, nullptr);
  const zip_int64_t index = zip_name_locate(archive, "3D/3dmodel.model", 0);
  ASSERT_GE(index, 0);
  zip_stat_t stat;
  ASSERT_EQ(zip_stat_index(archive, static_cast<zip_uint64_t>(index), 0, &stat), 0);
  std::string model(stat.size, '\0');
  zip_file_t* file = zip_fopen_index(archive, static_cast<zip_uint64_t>(index), 0);
  ASSERT_NE(file, nullptr);
  ASSERT_EQ(zip_fread(file, model.data(), model.size()), static_cast<zip_int64_t>(model.size()));
  zip_fclose(file);
  const std::size_t at = model.find("unit=\"millimeter\"");
  ASSERT_NE(at, std::string::npos);
  model.replace(at, 17, "unit=\"" + unit + "\"");
  static std::string kept;  // libzip reads the buffer at zip_close
  kept = model;
  zip_source_t* source = zip_source_buffer(archive, kept.data(), kept.size(), 0);
  ASSERT_NE(source, nullptr);
  ASSERT_EQ(zip_file_replace(archive, static_cast<zip_uint64_t>(index), source, 0), 0);
  ASSERT_EQ(zip_close(archive), 0);
}

TEST(ThreeMfUnit, AFileInInchesLoadsInMillimetresWithoutAWarning) {
  const fs::path path = testing::fresh_temp_dir() / "box.3mf";
  write_3mf(path, box_mm(4, 3, 2));  // written as 4 x 3 x 2 "units"
  set_3mf_unit(path, "inch");
  const MeshLoadResult inches = load_mesh(path);
  EXPECT_TRUE(inches.warnings.empty()) << inches.warnings.front();
  const Eigen::Vector3d size = bounding_box(inches.mesh).sizes();
  EXPECT_NEAR(size.x(), 4 * 25.4, 1e-4);
  EXPECT_NEAR(size.y(), 3 * 25.4, 1e-4);
  EXPECT_NEAR(size.z(), 2 * 25.4, 1e-4);
  // Giving the same unit is fine; another scale is ignored, with a warning naming both.
  EXPECT_TRUE(load_mesh(path, 25.4).warnings.empty());
  const MeshLoadResult overridden = load_mesh(path, 1000.0);
  EXPECT_NEAR(bounding_box(overridden.mesh).sizes().x(), 4 * 25.4, 1e-4);
  ASSERT_EQ(overridden.warnings.size(), 1u);
  EXPECT_NE(overridden.warnings[0].find("inch"), std::string::npos) << overridden.warnings[0];
  EXPECT_NE(overridden.warnings[0].find("ignored"), std::string::npos) << overridden.warnings[0];
}

TEST(ThreeMfUnit, MicronsAndMetresToo) {
  const fs::path path = testing::fresh_temp_dir() / "box.3mf";
  write_3mf(path, box_mm(40000, 30000, 20000));
  set_3mf_unit(path, "micron");
  EXPECT_NEAR(bounding_box(load_mesh(path).mesh).sizes().x(), 40.0, 1e-4);
  write_3mf(path, box_mm(0.04, 0.03, 0.02));
  set_3mf_unit(path, "meter");
  EXPECT_NEAR(bounding_box(load_mesh(path).mesh).sizes().x(), 40.0, 1e-4);
}

}  // namespace
}  // namespace tipforge
