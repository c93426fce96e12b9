// The printed tip on the real Baxter finger (../shared/data/baxter, Rethink's meshes in metres):
// the rail measured from standard_narrow.STL matches the template, the finger placed as the xacro
// files say does not touch our tip, and the rail sits in the slot with the template's clearance.

#include "solid_internal.hpp"
#include "solid_test_support.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/solid/solid.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace tipforge {
namespace {

using testing::intervals_at_x;
using testing::intervals_at_y;
using testing::slice;

/// standard_narrow.xacro: the tip joint of the right finger (reflect = -1) is at
/// (0, reflect · 0.01725, 0.075) m with no rotation, and neither visual is rotated for an inner
/// grasp; so a finger point p is at p − (0, −17.25, 75) mm in the tip frame.
const Eigen::Vector3d kTipFrameInFinger(0, -17.25, 75);

TriangleMesh finger_in_tip_frame(const std::filesystem::path& data) {
  TriangleMesh finger = load_mesh(data / "baxter/standard_narrow.STL", 1000.0).mesh;
  transform_mesh(finger, Eigen::Matrix3d::Identity(), -kTipFrameInFinger);
  return finger;
}

double widest(const std::vector<std::pair<double, double>>& intervals, bool low) {
  double v = low ? 1e9 : -1e9;
  for (const auto& [a, b] : intervals) v = low ? std::min(v, a) : std::max(v, b);
  return v;
}

TEST(BaxterFit, RailMeasuredFromTheFingerMatchesTheTemplate) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const TriangleMesh finger = finger_in_tip_frame(data);
  const RailSpec& rail = testing::baxter_mount().rail;
  // The straight part of the rail, between the gussets and the ridge (tip z −30 … −6).
  for (double z = -30; z <= -6; z += 2.0) {
    if (z > -20.5 && z < -16.5) continue;  // the upper pair of gussets
    const auto s = slice(finger, z);
    SCOPED_TRACE("z = " + std::to_string(z));
    const auto web = intervals_at_y(s, 0.5 * (rail.back_limit_y_mm + rail.flange_bottom_y_mm));
    ASSERT_EQ(web.size(), 1u);
    EXPECT_NEAR(web[0].second - web[0].first, rail.web_width_mm, 0.05);
    EXPECT_NEAR(0.5 * (web[0].first + web[0].second), rail.centre_x_mm, 0.05);
    const auto flange = intervals_at_y(s, 0.5 * (rail.flange_bottom_y_mm + rail.flange_top_y_mm));
    ASSERT_EQ(flange.size(), 1u);
    EXPECT_NEAR(0.5 * (flange[0].first + flange[0].second), rail.centre_x_mm, 0.05);
    // The flange edges have shallow grooves: its widest extent is the envelope.
    double lo = 1e9, hi = -1e9;
    for (double y = rail.flange_bottom_y_mm + 0.05; y < rail.flange_top_y_mm - 0.05; y += 0.05) {
      const auto row = intervals_at_y(s, y);
      lo = std::min(lo, widest(row, true)), hi = std::max(hi, widest(row, false));
    }
    EXPECT_NEAR(hi - lo, rail.flange_width_mm, 0.05);
    const auto column = intervals_at_x(s, rail.centre_x_mm + 3.0);  // through the flange beside the web
    ASSERT_GE(column.size(), 1u);
    EXPECT_NEAR(column.back().first, rail.flange_bottom_y_mm, 0.05);
    EXPECT_NEAR(widest(intervals_at_x(s, rail.centre_x_mm), false), rail.flange_top_y_mm, 0.05);
  }
  // The ridge near the finger's end and the end itself.
  const auto ridge = slice(finger, -4.4);
  EXPECT_NEAR(widest(intervals_at_x(ridge, rail.centre_x_mm), false), rail.flange_top_y_mm + rail.ridge_height_mm,
              0.05);
  const auto ridge_row = intervals_at_y(ridge, rail.flange_top_y_mm + 0.5 * rail.ridge_height_mm);
  ASSERT_EQ(ridge_row.size(), 1u);
  EXPECT_NEAR(ridge_row[0].second - ridge_row[0].first, rail.ridge_width_mm, 0.05);
  EXPECT_NEAR(bounding_box(finger).max().z(), rail.end_z_mm, 0.05);
  // The gussets stay inside their 45° envelope of leg rail.gusset_mm.
  for (const double z : {-33.0, -32.6, -18.5}) {
    const auto s = slice(finger, z);
    for (double y = rail.flange_bottom_y_mm - 2.0; y < rail.flange_bottom_y_mm - 0.02; y += 0.05) {
      const double half = rail.web_width_mm / 2 + std::max(0.0, rail.gusset_mm - (rail.flange_bottom_y_mm - y));
      for (const auto& [a, b] : intervals_at_y(s, y)) {
        EXPECT_GE(a, rail.centre_x_mm - half - 0.05) << "z " << z << " y " << y;
        EXPECT_LE(b, rail.centre_x_mm + half + 0.05) << "z " << z << " y " << y;
      }
    }
  }
}

// With a rigid print's clearance (docs/printing.md) the slot is the rail's envelope plus a gap; the
// default TPU slot (0, a press fit) is checked against the same mesh by mount_check_test.cpp.
TEST(BaxterFit, FingerDoesNotTouchOurRigidTipAndTheRailHasTheClearance) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const TriangleMesh finger = finger_in_tip_frame(data);
  MountTemplate mount = testing::baxter_mount();
  apply_mount_overrides(mount, {{"slot.clearance_mm", "0.2"}});
  const MountGeometry g = mount_geometry(mount);
  const double c = mount.slot.clearance_mm;
  for (const auto& surface : {PadSurface{[](double, double) { return 0.0; }, 15, 20},
                              PadSurface{[](double x, double) { return std::abs(x); }, 15, 20}}) {
    const SolidResult tip = build_fingertip_solid(surface, mount);
    ASSERT_TRUE(tip.valid);
    EXPECT_FALSE(meshes_intersect(finger, tip.mesh));
  }
  // At every height of the slot, each point of the rail's cross-section lies inside the slot
  // profile, and the gaps on the faces that bound the rail are the clearance ± 0.3 mm.
  for (double z = g.bottom_z + 0.5; z < g.slot_top_z - 0.5; z += 1.0) {
    SCOPED_TRACE("z = " + std::to_string(z));
    const auto s = slice(finger, z);
    double min_gap = 1e9;
    for (const Eigen::Vector2d& p : testing::slice_points(s)) {
      if (p.y() < g.back_y) continue;  // behind the tip
      EXPECT_TRUE(testing::inside_polygon(g.slot_profile, p)) << p.transpose();
      min_gap = std::min(min_gap, solid_detail::distance_to_polygon(g.slot_profile, p));
    }
    EXPECT_GE(min_gap, c - 0.3);
  }
  // The bounding faces at the straight part: flange sides, flange bottom, ridge top, web.
  const auto s = slice(finger, -10.0);
  const double chamber_half = mount.rail.flange_width_mm / 2 + c;
  double lo = 1e9, hi = -1e9;
  for (double y = mount.rail.flange_bottom_y_mm + 0.05; y < mount.rail.flange_top_y_mm - 0.05; y += 0.05) {
    const auto row = intervals_at_y(s, y);
    lo = std::min(lo, widest(row, true)), hi = std::max(hi, widest(row, false));
  }
  EXPECT_NEAR((mount.rail.centre_x_mm - chamber_half) - lo, -c, 0.3);
  EXPECT_NEAR(hi - (mount.rail.centre_x_mm + chamber_half), -c, 0.3);
  const auto flange_column = intervals_at_x(s, mount.rail.centre_x_mm + 3.0);
  EXPECT_NEAR(flange_column.back().first - g.chamber_floor_y, c, 0.3);
  const auto web = intervals_at_y(s, g.back_y + 0.5);
  ASSERT_EQ(web.size(), 1u);
  EXPECT_NEAR(web[0].first - (mount.rail.centre_x_mm - mount.rail.web_width_mm / 2 - c), c, 0.3);
  EXPECT_NEAR((mount.rail.centre_x_mm + mount.rail.web_width_mm / 2 + c) - web[0].second, c, 0.3);
  const auto ridge = slice(finger, -4.4);
  EXPECT_NEAR(g.slot_roof_y - widest(intervals_at_x(ridge, mount.rail.centre_x_mm), false), c, 0.3);
  // The cap rests on the finger's end.
  EXPECT_NEAR(g.slot_top_z - bounding_box(finger).max().z(), c, 0.3);
}

TEST(BaxterFit, StockTipPlacedByTheXacroCutsIntoTheRail) {
  // docs/architecture.md, "Mount": the two Rethink meshes disagree; the stock rubber tip is a press fit that, placed
  // as the xacro says, overlaps the flange along the whole rail. Our tip is placed on the rail.
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const TriangleMesh finger = finger_in_tip_frame(data);
  const TriangleMesh stock = load_mesh(data / "baxter/basic_soft_tip.STL", 1000.0).mesh;
  EXPECT_TRUE(meshes_intersect(finger, stock));
  const auto s = slice(stock, -15.0);
  // Stock chamber and neck at mid-length (numbers of docs/mounts.md).
  const auto chamber = intervals_at_y(s, 3.5);
  ASSERT_EQ(chamber.size(), 2u);
  const double stock_chamber = chamber[1].first - chamber[0].second;
  const auto neck = intervals_at_y(s, 1.0);
  ASSERT_EQ(neck.size(), 2u);
  const double stock_neck = neck[1].first - neck[0].second;
  const MountTemplate mount = testing::baxter_mount();
  std::cout << "stock basic_soft_tip at z = -15: chamber " << stock_chamber << " mm wide (ours "
            << mount.rail.flange_width_mm + 2 * mount.slot.clearance_mm << "), neck " << stock_neck << " mm (ours "
            << mount.rail.web_width_mm + 2 * mount.slot.clearance_mm
            << "), centred at x = " << 0.5 * (chamber[1].first + chamber[0].second) << " (ours "
            << mount.rail.centre_x_mm << ")\n";
  EXPECT_NEAR(stock_chamber, 8.56, 0.3);
  EXPECT_NEAR(stock_neck, 3.06, 0.3);
  EXPECT_LT(stock_chamber, mount.rail.flange_width_mm);  // the press fit
}

}  // namespace
}  // namespace tipforge
