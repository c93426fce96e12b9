#include "tipforge/solid/solid.hpp"
#include "expect_error.hpp"

#include "solid_test_support.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_report.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tipforge {
namespace {

using testing::baxter_mount;

void expect_valid(const SolidResult& r) {
  for (const auto& c : r.validation) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
  EXPECT_TRUE(r.valid);
  EXPECT_GT(r.volume_mm3, 0);
  EXPECT_NEAR(r.volume_mm3, r.expected_volume_mm3, 0.01 * r.expected_volume_mm3);
  EXPECT_EQ(r.triangles, r.mesh.faces.size());
  const MeshReport report = report_mesh(r.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_EQ(report.components, 1u);
}

/// Highest y (toward the object) of the solid over the pad centre line, in T.
double top_y(const TriangleMesh& mesh) {
  return bounding_box(mesh).max().y();
}

TEST(Solid, FlatTipIsOneValidShellInTheTipFrame) {
  const MountTemplate mount = baxter_mount();
  const MountGeometry g = mount_geometry(mount);
  const SolidResult r = build_fingertip_solid({[](double, double) { return 0.0; }, 15, 20}, mount);
  expect_valid(r);
  EXPECT_DOUBLE_EQ(r.pad_shift_mm, 0.0);
  EXPECT_EQ(r.grid_x, 75u);
  EXPECT_EQ(r.grid_y, 100u);
  // In Rethink's tip frame: body across the rail, pad face at the template's origin, cap on top.
  const Eigen::AlignedBox3d box = bounding_box(r.mesh);
  EXPECT_NEAR(box.min().x(), g.min_x, 1e-9);
  EXPECT_NEAR(box.max().x(), g.max_x, 1e-9);
  EXPECT_NEAR(box.min().y(), g.back_y, 1e-9);
  EXPECT_NEAR(box.max().y(), 9.2, 1e-9);
  EXPECT_NEAR(box.min().z(), g.bottom_z, 1e-9);
  EXPECT_NEAR(box.max().z(), g.top_z, 1e-9);
  // Analytic: body minus slot plus the 0.686 mm pad plate of 15 × 20 mm.
  EXPECT_NEAR(r.volume_mm3, g.volume_mm3 + 15 * 20 * (9.2 - g.front_y), 0.5);
  EXPECT_NEAR(r.min_wall_over_slot_mm, mount.slot.min_wall_mm, 1e-6);
}

TEST(Solid, VGrooveEdgeTip) {
  // A 90° edge of an object lying along the finger: the pad copies it, S = |x|.
  const SolidResult r = build_fingertip_solid({[](double x, double) { return std::abs(x); }, 15, 20}, baxter_mount());
  expect_valid(r);
  EXPECT_DOUBLE_EQ(r.pad_shift_mm, 0.0);
  EXPECT_NEAR(top_y(r.mesh), 9.2 + 7.5, 1e-9);
  EXPECT_NEAR(r.max_pad_height_mm, 9.2 + 7.5 - mount_geometry(baxter_mount()).front_y, 1e-9);
}

TEST(Solid, SphericalCradle) {
  const double radius = 15;
  const SolidResult r = build_fingertip_solid(
      {[&](double x, double y) { return radius - std::sqrt(radius * radius - x * x - y * y); }, 15, 20},
      baxter_mount());
  expect_valid(r);
  EXPECT_DOUBLE_EQ(r.pad_shift_mm, 0.0);
}

TEST(Solid, GrooveAcrossTheFingerWithAnOffCentreKink) {
  // A 120° edge across the finger, off the grid lines, lying 0.4 mm below the flat tip's plane:
  // still above the minimum wall, so not shifted.
  const SolidResult r = build_fingertip_solid(
      {[](double, double y) { return std::abs(y - 1.234) * std::tan(30.0 * M_PI / 180) - 0.4; }, 15, 20},
      baxter_mount());
  expect_valid(r);
  EXPECT_DOUBLE_EQ(r.pad_shift_mm, 0.0);
}

TEST(Solid, DeepGrooveIsShiftedToKeepTheMinimumWall) {
  // A groove across the finger whose bottom (on a grid line, y = 0) lies 6 mm below the contact
  // plane: 5.4 mm too low for a 1.5 mm wall over the slot.
  const MountTemplate mount = baxter_mount();
  const MountGeometry g = mount_geometry(mount);
  const PadSurface deep{[](double, double y) { return 0.8 * std::abs(y) - 6.0; }, 15, 20};
  const SolidResult r = build_fingertip_solid(deep, mount);
  expect_valid(r);
  const double expected_shift = g.front_y + mount.pad.min_height_mm - (9.2 - 6.0);
  EXPECT_NEAR(r.pad_shift_mm, expected_shift, 1e-6);
  EXPECT_NEAR(r.fingertip_to_tip.translation.y(), 9.2 + r.pad_shift_mm, 1e-12);
  // The groove's bottom sits pad.min_height above the body's front face.
  const Eigen::Vector3d bottom = r.fingertip_to_tip.apply({0, 0, deep.height(0, 0)});
  EXPECT_NEAR(bottom.y(), g.front_y + mount.pad.min_height_mm, 1e-6);
  EXPECT_GE(r.min_wall_over_slot_mm, mount.slot.min_wall_mm - 1e-9);
  // The exported rule gives the shift the solid applied, without building it.
  EXPECT_EQ(solid_pad_shift(deep, mount, SolidOptions{}.resolution_mm), r.pad_shift_mm);

  // With the policy 'fail' the same surface is an input error naming the wall.
  SolidOptions strict;
  strict.thin_wall = ThinWallPolicy::fail;
  try {
    (void)build_fingertip_solid(deep, mount, strict);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("slot.min_wall_mm"), std::string::npos) << e.what();
  }
}

TEST(Solid, PadAboveTheContactPlaneMovesInToTheFlatFace) {
  // A cradle whose lowest point lies 1.5 mm above F's origin (a corner cavity that starts above the
  // contact plane): moved in until that point is pad.min_height above the flat pad's face, so the
  // tip is 1.4 mm thinner, and never closer to the finger than the flat tip. The cradle's bottom
  // (0, 0) is between print-grid nodes (0.1 mm off), hence the 1e-3 tolerances.
  const MountTemplate mount = baxter_mount();
  const double m = mount.pad.min_height_mm;
  const PadSurface high{[](double x, double y) { return 1.5 + 0.02 * (x * x + y * y); }, 15, 20};
  const SolidResult r = build_fingertip_solid(high, mount);
  expect_valid(r);
  EXPECT_NEAR(r.pad_shift_mm, m - 1.5, 1e-3);
  EXPECT_NEAR(r.fingertip_to_tip.translation.y(), 9.2 + r.pad_shift_mm, 1e-12);
  const Eigen::Vector3d lowest = r.fingertip_to_tip.apply({0, 0, high.height(0, 0)});
  EXPECT_NEAR(lowest.y(), 9.2 + m, 1e-3);
  EXPECT_GE(lowest.y(), 9.2 + m - 1e-3);
  const SolidResult flat = build_fingertip_solid({[](double, double) { return 0.0; }, 15, 20}, mount);
  EXPECT_NEAR(r.thickness_mm, flat.thickness_mm + high.height(7.5, 10) + r.pad_shift_mm, 1e-6);
  EXPECT_GE(r.min_wall_over_slot_mm, mount.slot.min_wall_mm - 1e-9);
  EXPECT_EQ(solid_pad_shift(high, mount, SolidOptions{}.resolution_mm), r.pad_shift_mm);
  // Under the policy 'fail' too: moving in never thins the wall.
  SolidOptions strict;
  strict.thin_wall = ThinWallPolicy::fail;
  EXPECT_EQ(build_fingertip_solid(high, mount, strict).pad_shift_mm, r.pad_shift_mm);
  // Surfaces whose lowest point is within pad.min_height of F's origin, or below it within the
  // wall's allowance, stay where they are.
  EXPECT_EQ(solid_pad_shift({[m](double x, double) { return std::abs(x - 0.1) + 0.9 * m; }, 15, 20}, mount, 0.2), 0.0);
  EXPECT_EQ(solid_pad_shift({[](double x, double) { return std::abs(x) - 0.3; }, 15, 20}, mount, 0.2), 0.0);
}

TEST(Solid, PadShiftRuleUsesTheLowestPrintGridNode) {
  const MountTemplate mount = baxter_mount();
  const MountGeometry g = mount_geometry(mount);
  // A pad high above the body needs no shift.
  EXPECT_EQ(solid_pad_shift({[](double, double) { return 0.0; }, 15, 20}, mount, 0.2), 0.0);
  // A dip at x = 0.1 mm: on the 0.2 mm grid a node sits on it, on the 0.4 mm grid none does.
  const PadSurface dip{[](double x, double) { return std::abs(x - 0.1) - 6.0; }, 15, 20};
  const double needed = g.front_y + mount.pad.min_height_mm;
  EXPECT_NEAR(solid_pad_shift(dip, mount, 0.2), needed - (9.2 - 6.0), 1e-9);
  EXPECT_LT(solid_pad_shift(dip, mount, 0.4), needed - (9.2 - 6.0) - 0.05);
  EXPECT_THROW_NAMING((void)solid_pad_shift(dip, mount, 0.01), InvalidInput, "resolution_mm", "got 0.010");
}

/// Least distance from a point of the x-y plane of T to the slot's cross-section (0 inside it).
double distance_to_slot(const MountGeometry& g, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  bool inside = false;
  const auto& poly = g.slot_profile;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d& a = poly[k];
    const Eigen::Vector2d& b = poly[(k + 1) % poly.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return inside ? 0.0 : best;
}

/// Every vertex of the solid over the slot's length keeps min_wall (Euclidean, the round offset)
/// to the slot, unless it lies on the slot's own surface or on the body's back face.
void expect_wall_everywhere(const SolidResult& r, const MountTemplate& mount) {
  const MountGeometry g = mount_geometry(mount);
  double thinnest = std::numeric_limits<double>::infinity();
  for (const auto& v : r.mesh.vertices) {
    if (!(v.z() > g.bottom_z + 1e-6 && v.z() < g.slot_top_z - 1e-6) || v.y() < g.back_y + 1e-9) continue;
    const double d = distance_to_slot(g, {v.x(), v.y()});
    if (d < 1e-6) continue;  // on the slot's surface
    // Only the front of the tip (the pad, or the body's front under it) carries the wall; the
    // body's sides keep theirs by the template's check.
    if (v.y() < g.slot_roof_y - 3.0) continue;
    thinnest = std::min(thinnest, d);
  }
  EXPECT_GE(thinnest, mount.slot.min_wall_mm - 1e-6);
}

TEST(Solid, PadSinksIntoTheBodyBesideTheFlange) {
  // A groove along the finger at x = 6.8 mm of F (1.3 mm beside the flange's edge offset by the
  // wall: no slot within min_wall under it), 3 mm below the contact plane. Against a flat front
  // face it needs a 2.2 mm shift; where the slot leaves room it sinks into the body instead, and
  // its flanks keep min_wall from the chamber (1.18 mm lower than the ridge channel) unshifted.
  const MountTemplate mount = baxter_mount();
  const MountGeometry g = mount_geometry(mount);
  const double m = mount.pad.min_height_mm;
  const PadSurface groove{[](double x, double) { return 0.8 * std::abs(x - 6.8) - 3.0; }, 15, 20};
  const SolidResult r = build_fingertip_solid(groove, mount);
  expect_valid(r);
  EXPECT_TRUE(r.sunk);
  const double flat_face_shift = g.front_y + m - (9.2 - 3.0);
  EXPECT_LT(r.pad_shift_mm, flat_face_shift - 1.5);
  EXPECT_GE(r.pad_shift_mm, 0.0);
  // The groove's bottom lies below the body's front face, the body is cut under it.
  const Eigen::Vector3d bottom = r.fingertip_to_tip.apply({6.8, 0, groove.height(6.8, 0)});
  EXPECT_LT(bottom.y(), g.front_y - 1.0);
  EXPECT_LT(r.body_top_under_pad_y_mm, g.front_y - 1.0);
  EXPECT_NEAR(r.lifted_fraction, 0.0, 1e-12);
  EXPECT_GE(r.min_wall_over_slot_mm, mount.slot.min_wall_mm - 1e-9);
  expect_wall_everywhere(r, mount);
  // The tip is thinner by about what the shift saved.
  const SolidResult flat_face = build_fingertip_solid(groove, mount, [] {
    SolidOptions o;
    o.supported = [](double, double) { return true; };
    return o;
  }());
  EXPECT_NEAR(flat_face.pad_shift_mm, r.pad_shift_mm, 1e-12);  // all supported: the same rule
  EXPECT_EQ(solid_pad_shift(groove, mount, 0.2), r.pad_shift_mm);
  const SolidPadPlacement where = solid_pad_placement(groove, mount, 0.2);
  EXPECT_TRUE(where.sunk);
  EXPECT_EQ(where.body_top_under_pad_y_mm, r.body_top_under_pad_y_mm);
  // Over the ridge channel the lowest printed height keeps the wall to the body's front face.
  EXPECT_NEAR(where.lowest_at(0.0), g.front_y + m - 9.2 - r.pad_shift_mm, 1e-9);
  EXPECT_LT(where.lowest_at(6.8), where.lowest_at(0.0) - 4.0);
  // A press fit and a rigid print's gap move the slot's faces; the sunken pad stays valid.
  for (const char* clearance : {"-0.1", "0.2"}) {
    MountTemplate other = baxter_mount();
    apply_mount_overrides(other, {{"slot.clearance_mm", clearance}});
    SCOPED_TRACE(std::string("clearance ") + clearance);
    const SolidResult c = build_fingertip_solid(groove, other);
    expect_valid(c);
    EXPECT_TRUE(c.sunk);
    expect_wall_everywhere(c, other);
  }
}

TEST(Solid, UnsupportedDipIsLiftedToTheWallNotShifted) {
  // A deep unsupported dip over the ridge channel (x = 0) next to a supported flat pad: the pad is
  // not shifted for it; the dip is raised to the wall (a plateau, reported): over the channel the
  // front face, beside it a little lower, where the disc around the channel's corner allows.
  const MountTemplate mount = baxter_mount();
  const MountGeometry g = mount_geometry(mount);
  const double m = mount.pad.min_height_mm;
  const PadSurface dip{[](double x, double y) { return std::abs(x) < 2 && std::abs(y) < 3 ? -4.0 : 0.0; }, 15, 20};
  SolidOptions options;
  options.supported = [](double x, double y) { return !(std::abs(x) < 2.5 && std::abs(y) < 3.5); };
  const SolidResult r = build_fingertip_solid(dip, mount, options);
  expect_valid(r);
  EXPECT_DOUBLE_EQ(r.pad_shift_mm, 0.0);
  // 20 × 29 nodes of the 76 × 101 are in the dip.
  EXPECT_NEAR(r.lifted_fraction, 20.0 * 29.0 / (76.0 * 101.0), 1e-9);
  EXPECT_GE(r.min_wall_over_slot_mm, mount.slot.min_wall_mm - 1e-9);
  const SolidPadPlacement where = solid_pad_placement(dip, mount, 0.2, options.supported);
  EXPECT_NEAR(where.lowest_at(0.0), g.front_y + m - 9.2, 1e-9);
  // Supported, the same dip shifts the whole pad outward by 3.2 mm, as before.
  EXPECT_NEAR(solid_pad_shift(dip, mount, 0.2), g.front_y + m - (9.2 - 4.0), 1e-9);
}

TEST(Solid, VeryDeepGrooveThatWouldExceedTheMaxHeightIsAClearError) {
  const PadSurface very_deep{[](double x, double) { return 2.0 * std::abs(x) - 10.0; }, 15, 20};
  try {
    (void)build_fingertip_solid(very_deep, baxter_mount());
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("pad.max_height_mm"), std::string::npos) << message;
    EXPECT_NE(message.find("shift"), std::string::npos) << message;
  }
  // A template that allows a taller pad builds it.
  MountTemplate tall = baxter_mount();
  apply_mount_overrides(tall, {{"pad.max_height_mm", "18"}});  // the groove spans 15 mm
  expect_valid(build_fingertip_solid(very_deep, tall));
}

TEST(Solid, NearFlatSurfaces) {
  // Ripples of 0.1 µm and a tilt of 1e-9: nearly coplanar triangles everywhere.
  expect_valid(build_fingertip_solid(
      {[](double x, double y) { return 1e-4 * std::sin(3 * x) * std::cos(2 * y); }, 15, 20}, baxter_mount()));
  expect_valid(build_fingertip_solid({[](double x, double y) { return 1e-9 * x - 2e-9 * y; }, 15, 20}, baxter_mount()));
}

TEST(Solid, FineResolution) {
  SolidOptions fine;
  fine.resolution_mm = 0.1;
  const SolidResult r = build_fingertip_solid(
      {[](double x, double y) { return 0.3 * std::abs(x) + 0.01 * y * y; }, 15, 20}, baxter_mount(), fine);
  expect_valid(r);
  EXPECT_EQ(r.grid_x, 150u);
  EXPECT_EQ(r.grid_y, 200u);
}

TEST(Solid, SmallerOffsetAndOverhangingPads) {
  // A pad narrower than the body, and one wider than it (overhangs both sides).
  expect_valid(build_fingertip_solid({[](double x, double) { return 0.5 * std::abs(x); }, 10, 14}, baxter_mount()));
  expect_valid(build_fingertip_solid({[](double x, double) { return 0.2 * std::abs(x); }, 18, 20}, baxter_mount()));
}

TEST(Solid, PadsFlushWithTheBodysEdges) {
  // Pad walls in the planes of the body's top, bottom and side faces (and, for the side, where a
  // face diagonal of an unsplit body would run through a pad vertex).
  struct Case {
    double x_offset, z, width, length;
  };
  for (const Case& c :
       {Case{0, -8.9, 15, 20}, Case{0, -24.9, 15, 20}, Case{2.5, -16.9, 10, 20}, Case{0, -16.9, 15, 36}}) {
    MountTemplate mount = baxter_mount();
    mount.fingertip_to_tip.translation.x() += c.x_offset;
    mount.fingertip_to_tip.translation.z() = c.z;
    SCOPED_TRACE("x offset " + std::to_string(c.x_offset) + ", z " + std::to_string(c.z));
    expect_valid(build_fingertip_solid({[](double x, double) { return 0.3 * std::abs(x); }, c.width, c.length}, mount));
  }
}

TEST(Solid, PressFitAndLooseClearances) {
  for (const char* clearance : {"-0.1", "0.3"}) {
    MountTemplate mount = baxter_mount();
    apply_mount_overrides(mount, {{"slot.clearance_mm", clearance}});
    expect_valid(build_fingertip_solid({[](double, double y) { return 0.02 * y * y; }, 15, 20}, mount));
  }
}

TEST(Solid, BadInputsAreClearErrors) {
  const MountTemplate mount = baxter_mount();
  EXPECT_THROW_NAMING((void)build_fingertip_solid({{}, 15, 20}, mount), InvalidInput, "no height function");
  EXPECT_THROW_NAMING((void)build_fingertip_solid({[](double, double) { return 0.0; }, 0, 20}, mount), InvalidInput,
                      "positive pad size", "width 0.000 mm");
  SolidOptions zero;
  zero.resolution_mm = 0;
  EXPECT_THROW_NAMING((void)build_fingertip_solid({[](double, double) { return 0.0; }, 15, 20}, mount, zero),
                      InvalidInput, "resolution_mm", "got 0.000");
  try {
    (void)build_fingertip_solid(
        {[](double x, double) { return x > 3 ? std::numeric_limits<double>::quiet_NaN() : 0.0; }, 15, 20}, mount);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(Solid, StlRoundTripStaysValid) {
  const SolidResult r = build_fingertip_solid({[](double x, double) { return std::abs(x); }, 15, 20}, baxter_mount());
  const auto dir = testing::fresh_temp_dir();
  write_stl(dir / "tip.stl", r.mesh);
  write_3mf(dir / "tip.3mf", r.mesh);
  const MeshLoadResult back = load_mesh(dir / "tip.stl");
  for (const auto& c : validate_solid_mesh(back.mesh, r.volume_mm3, 1e-4))
    EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
  const MeshLoadResult back_3mf = load_mesh(dir / "tip.3mf");
  EXPECT_NEAR(signed_volume(back_3mf.mesh), r.volume_mm3, 1e-3 * r.volume_mm3);
}

// ---- validate_solid_mesh on broken meshes -------------------------------------------------

TEST(ValidateSolidMesh, Cube) {
  for (const auto& c : validate_solid_mesh(testing::cube({0, 0, 0}, 2), 8.0)) EXPECT_TRUE(c.passed) << c.name;
}

bool check(const std::vector<ValidationCheck>& checks, const std::string& name) {
  for (const auto& c : checks) {
    if (c.name == name) return c.passed;
  }
  ADD_FAILURE() << "no check " << name;
  return false;
}

TEST(ValidateSolidMesh, FindsEachDefect) {
  TriangleMesh open = testing::cube({0, 0, 0}, 1);
  open.faces.pop_back();
  EXPECT_FALSE(check(validate_solid_mesh(open), "closed"));

  TriangleMesh inverted = testing::cube({0, 0, 0}, 1);
  for (auto& f : inverted.faces) std::swap(f[1], f[2]);
  EXPECT_FALSE(check(validate_solid_mesh(inverted), "outward_oriented"));

  TriangleMesh two = testing::cube({0, 0, 0}, 1);
  append_mesh(two, testing::cube({3, 0, 0}, 1));
  EXPECT_FALSE(check(validate_solid_mesh(two), "one_component"));

  // A cube with an internal void: the inner cube turned inside out.
  TriangleMesh hollow = testing::cube({0, 0, 0}, 4);
  TriangleMesh cavity = testing::cube({0, 0, 0}, 2);
  for (auto& f : cavity.faces) std::swap(f[1], f[2]);
  append_mesh(hollow, cavity);
  const auto hollow_checks = validate_solid_mesh(hollow, 64.0 - 8.0);
  EXPECT_FALSE(check(hollow_checks, "one_shell"));
  EXPECT_FALSE(check(hollow_checks, "one_component"));

  TriangleMesh crossing = testing::cube({0, 0, 0}, 2);
  append_mesh(crossing, testing::cube({1, 1, 1}, 2));
  EXPECT_FALSE(check(validate_solid_mesh(crossing), "no_self_intersections"));

  EXPECT_FALSE(check(validate_solid_mesh(testing::cube({0, 0, 0}, 2), 9.0), "volume_matches_estimate"));
  EXPECT_FALSE(check(validate_solid_mesh(TriangleMesh{}), "triangle_mesh"));
}

// ---- meshes_intersect -------------------------------------------------------------------------

TEST(MeshesIntersect, OverlapTouchNestAndApart) {
  const TriangleMesh a = testing::cube({0, 0, 0}, 2);
  EXPECT_TRUE(meshes_intersect(a, testing::cube({1.5, 0.3, 0.2}, 2)));  // overlapping
  EXPECT_TRUE(meshes_intersect(a, testing::cube({2, 0, 0}, 2)));        // sharing a face plane
  EXPECT_TRUE(meshes_intersect(a, testing::cube({0.1, 0, 0.2}, 0.5)));  // nested, surfaces apart
  EXPECT_FALSE(meshes_intersect(a, testing::cube({2.01, 0, 0}, 2)));    // 10 µm apart
  TriangleMesh soup = testing::cube({0.1, 0, 0}, 0.5);
  soup.faces.resize(3);  // an open soup inside a closed cube still counts as inside
  EXPECT_TRUE(meshes_intersect(a, soup));
}

}  // namespace
}  // namespace tipforge
