// The print plate: orientation, overhangs, layout, the named 3MF, the G-code stats, and one real
// slice with PrusaSlicer (quickstart.sh installs it for `test`; without it that test skips).

#include "tipforge/print/plate.hpp"

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>
#include <zip.h>
#include <Eigen/Geometry>

#include <regex>
#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

TriangleMesh box_at(const Eigen::Vector3d& size, const Eigen::Vector3d& min) {
  TriangleMesh box = make_box(size.x(), size.y(), size.z(), 2 * size.maxCoeff());
  transform_mesh(box, Eigen::Matrix3d::Identity(), min + 0.5 * size);
  return box;
}

/// A tip-like solid in T: a 15 x 13 x 36 body with a 6 x 4 x 10 block sticking out at +y (the "pad").
TriangleMesh tip_like() {
  TriangleMesh tip = box_at({15, 13, 36}, {-7.5, -0.2, -33});
  append_mesh(tip, box_at({6, 4, 10}, {-3, 12.8, -20}));
  return tip;
}

std::string model_of(const fs::path& file) {
  int code = 0;
  zip_t* archive = zip_open(file.c_str(), ZIP_RDONLY, &code);
  EXPECT_NE(archive, nullptr);
  if (archive == nullptr) return "";
  zip_stat_t stat;
  zip_stat(archive, "3D/3dmodel.model", 0, &stat);
  std::string model(stat.size, '\0');
  zip_file_t* entry = zip_fopen(archive, "3D/3dmodel.model", 0);
  zip_fread(entry, model.data(), model.size());
  zip_fclose(entry);
  zip_close(archive);
  return model;
}

TEST(PrintRotation, PadUpTurnsThePadNormalUpOnSideTheAcrossAxis) {
  const Eigen::Matrix3d up = print_rotation(PrintOrientation::pad_up);
  EXPECT_LT((up * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(up.determinant(), 1.0, 1e-15);
  const Eigen::Matrix3d side = print_rotation(PrintOrientation::on_side);
  EXPECT_LT((side * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(side.determinant(), 1.0, 1e-15);
}

TEST(OverhangArea, CountsDownFacingFacesOffTheBedOnly) {
  EXPECT_NEAR(overhang_area_mm2(box_at({10, 10, 5}, {0, 0, 0})), 0.0, 1e-9);
  // A 10 x 10 slab on a 2 x 2 post: the slab's whole underside overhangs (the post's is on the bed).
  TriangleMesh mushroom = box_at({2, 2, 2}, {4, 4, 0});
  append_mesh(mushroom, box_at({10, 10, 2}, {0, 0, 2}));
  EXPECT_NEAR(overhang_area_mm2(mushroom), 100.0, 1e-9);
  // Faces tilted 60 degrees from the wall count at 45 degrees and not at 70.
  TriangleMesh tilted = box_at({10, 10, 10}, {-5, -5, -5});
  transform_mesh(tilted, Eigen::AngleAxisd(60.0 * 3.14159265358979 / 180, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                 Eigen::Vector3d::Zero());
  EXPECT_GT(overhang_area_mm2(tilted, 45),
            90.0);  // the face looking down at 60 degrees (the lowest edge is on the bed)
  EXPECT_NEAR(overhang_area_mm2(tilted, 70), 0.0, 1e-9);
  EXPECT_NEAR(overhang_area_mm2(mushroom, 90), 0.0, 1e-9);
}

TEST(Plate, TwoCopiesOfEachTipNamedOnTheBedApartAndInMillimetres) {
  const fs::path file = testing::fresh_temp_dir() / "plate.3mf";
  const TriangleMesh tip = box_at({15, 17, 36}, {-7.5, -0.2, -33});
  const PlateResult plate = write_plate({{"I", tip}, {"flat", tip}}, file);
  ASSERT_EQ(plate.parts.size(), 4u);
  EXPECT_EQ(plate.parts[0].name, "tip_I #1");
  EXPECT_EQ(plate.parts[3].name, "tip_flat #2");
  for (std::size_t a = 0; a < plate.parts.size(); ++a) {
    const Eigen::AlignedBox3d& box = plate.parts[a].box;
    EXPECT_NEAR(box.min().z(), 0.0, 1e-9);
    EXPECT_NEAR(box.sizes().z(), 17.0, 1e-9);  // pad up: T's y extent (13 + 4) is the height
    EXPECT_GE(box.min().x(), 0.0);
    EXPECT_LE(box.max().x(), 250.0);
    EXPECT_LE(box.max().y(), 210.0);
    EXPECT_NEAR(plate.parts[a].overhang_area_mm2, 0.0, 1e-9) << "pad up: nothing overhangs this tip";
    for (std::size_t b = a + 1; b < plate.parts.size(); ++b) {
      const Eigen::AlignedBox2d pa(box.min().head<2>(), box.max().head<2>());
      const Eigen::AlignedBox2d pb(plate.parts[b].box.min().head<2>(), plate.parts[b].box.max().head<2>());
      EXPECT_GE(pa.exteriorDistance(pb), 6.0 - 1e-9) << a << " " << b;
    }
  }
  const std::string model = model_of(file);
  EXPECT_NE(model.find("unit=\"millimeter\""), std::string::npos);
  const auto count = [&model](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = model.find(what); at != std::string::npos; at = model.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<object id="), 4u);
  EXPECT_NE(model.find("name=\"tip_flat #2\""), std::string::npos);
  EXPECT_EQ(count("<item objectid="), 4u);
  // Read back (all objects merged): four tips' worth of volume.
  const double tip_volume = signed_volume(tip);
  EXPECT_NEAR(signed_volume(load_mesh(file).mesh), 4 * tip_volume, 1e-3 * tip_volume);
  // On its side the pad's block overhangs: its underside is off the bed.
  PlateOptions side;
  side.orientation = PrintOrientation::on_side;
  const PlateResult sideways = write_plate({{"I", tip_like()}}, file, side);
  EXPECT_NEAR(sideways.parts[0].overhang_area_mm2, 40.0, 1e-9);  // the block's -x face, 4 x 10 mm
}

TEST(Plate, BadInputAndATooSmallBedAreErrors) {
  const fs::path file = testing::fresh_temp_dir() / "plate.3mf";
  EXPECT_THROW_NAMING((void)write_plate({}, file), InvalidInput, "no tip");
  PlateOptions tiny;
  tiny.bed_size_mm = {30, 30};
  EXPECT_THROW_NAMING((void)write_plate({{"I", tip_like()}}, file, tiny), InvalidInput, "bed");
  PlateOptions none;
  none.copies = 0;
  EXPECT_THROW_NAMING((void)write_plate({{"I", tip_like()}}, file, none), InvalidInput, "copies");
  EXPECT_FALSE(fs::exists(file));
}

TEST(GcodeStats, DurationsAndTheSlicersComments) {
  EXPECT_DOUBLE_EQ(parse_slicer_duration("1h 2m 3s"), 3723);
  EXPECT_DOUBLE_EQ(parse_slicer_duration("45s"), 45);
  EXPECT_DOUBLE_EQ(parse_slicer_duration("1d 0h 1m 0s"), 86460);
  EXPECT_THROW_NAMING((void)parse_slicer_duration("soon"), InvalidInput, "soon");
  const fs::path dir = testing::fresh_temp_dir();
  write_text_file_atomically(dir / "a.gcode",
                             "G1 X1\n; filament used [mm] = 1234.5\n; filament used [g] = 3.7\n"
                             "; estimated printing time (normal mode) = 1h 5m 0s\n");
  const GcodeStats stats = read_gcode_stats(dir / "a.gcode");
  EXPECT_DOUBLE_EQ(stats.print_time_s, 3900);
  EXPECT_DOUBLE_EQ(stats.filament_mm, 1234.5);
  ASSERT_TRUE(stats.filament_g.has_value());
  EXPECT_DOUBLE_EQ(*stats.filament_g, 3.7);
  write_text_file_atomically(dir / "b.gcode", "G1 X1\n");
  EXPECT_THROW_NAMING((void)read_gcode_stats(dir / "b.gcode"), InvalidInput, "b.gcode", "printing time");
}

TEST(GcodeStats, PrusaSlicerSlicesThePlateWithTheTpuProfile) {
  const fs::path slicer = find_prusa_slicer();
  if (slicer.empty()) GTEST_SKIP() << "prusa-slicer not installed: slicing test skipped";
  const fs::path dir = testing::fresh_temp_dir();
  const PlateResult plate = write_plate({{"I", tip_like()}}, dir / "plate.3mf");
  const fs::path ini = testing::source_dir() / "templates" / "print" / "tpu95a_prusaslicer.ini";
  const GcodeStats stats = slice_plate(slicer, plate.file, ini, dir / "plate.gcode");
  EXPECT_TRUE(fs::is_regular_file(dir / "plate.gcode"));
  EXPECT_GT(stats.print_time_s, 60.0);
  EXPECT_GT(stats.filament_mm, 100.0);
  ASSERT_TRUE(stats.filament_g.has_value());
  // Filament grams = volume · 1.21 g/cm³ (the profile's density).
  const double filament_cm3 = stats.filament_mm * 3.14159265358979 * 0.875 * 0.875 / 1000;
  EXPECT_NEAR(*stats.filament_g, 1.21 * filament_cm3, 0.02 * *stats.filament_g);
  const std::string gcode = read_file(dir / "plate.gcode");
  EXPECT_NE(gcode.find("; filament_type = FLEX"), std::string::npos);
  EXPECT_NE(gcode.find("; support_material = 0"), std::string::npos);
  // A plate the slicer cannot read fails naming the log and leaves no G-code behind.
  write_text_file_atomically(dir / "bad.3mf", "not a zip");
  EXPECT_THROW_NAMING((void)slice_plate(slicer, dir / "bad.3mf", ini, dir / "bad.gcode"), IoError, "bad.3mf",
                      "slicer.log");
  EXPECT_FALSE(fs::exists(dir / "bad.gcode"));
}

}  // namespace
}  // namespace tipforge
