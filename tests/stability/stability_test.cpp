// Pull test: analytic cases (flat pads on a box, a V-groove on an octagonal bar, a caging pad),
// scaling laws, finger-swap symmetry, perturbed executions' determinism.

#include "tipforge/stability/stability.hpp"
#include "expect_error.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tipforge {
namespace {

constexpr double mu = 0.5;
constexpr double grip = 20;

/// Options with a cap far above every pull of these tests.
StabilityOptions uncapped(double friction = mu, double force = grip) {
  StabilityOptions o;
  o.friction = friction;
  o.grip_force_n = force;
  o.pull_cap_n = 1e6;
  o.threads = 1;
  return o;
}

/// A flat pad w × l (mm) on a 0.5 mm grid at z = 0 of its frame.
std::vector<Eigen::Vector3d> flat_points(double w, double l, double step = 0.5) {
  std::vector<Eigen::Vector3d> pts;
  for (double y = -0.5 * l; y <= 0.5 * l + 1e-9; y += step) {
    for (double x = -0.5 * w; x <= 0.5 * w + 1e-9; x += step) pts.emplace_back(x, y, 0);
  }
  return pts;
}

/// Flat 15 × 20 mm pads on the faces x = ±h of a cube of side 2h through its centre, fingers along
/// world Z: finger 1's Z^F = +X (toward the object), Y^F = +Z, X^F = +Y.
StabilityGrasp box_grasp(double h) {
  StabilityGrasp g;
  g.pads[0].frame = frame_from_z_and_y(Eigen::Vector3d(-h, 0, 0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  g.pads[1].frame = frame_from_z_and_y(Eigen::Vector3d(h, 0, 0), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  for (PlacedPad& pad : g.pads) {
    pad.points = flat_points(15, 20);
    pad.opening = -pad.frame.rotation.col(2);
  }
  g.gripper_pose = frame_from_z_and_y(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  return g;
}

std::size_t at(PullDirection d) {
  return static_cast<std::size_t>(d);
}

TEST(Stability, FlatPadsOnABoxHoldTwiceMuFLaterallyAndTwiceFAlongTheAxis) {
  const StabilityObject box(make_box(40, 40, 40, 2.0));
  const StabilityResult r = grasp_stability(box, box_grasp(20), uncapped());
  EXPECT_EQ(r.contacts[0], r.contacts[1]);
  EXPECT_GT(r.contacts[0], 1000U);
  for (const PullDirection d :
       {PullDirection::plus_x, PullDirection::minus_x, PullDirection::plus_y, PullDirection::minus_y}) {
    EXPECT_NEAR(r.pull_n[at(d)], 2 * mu * grip, 0.02 * 2 * mu * grip) << pull_direction_name(d);
    EXPECT_FALSE(r.unbounded[at(d)]);
  }
  EXPECT_NEAR(r.pull_n[at(PullDirection::plus_z)], 2 * grip, 0.02 * 2 * grip);
  EXPECT_NEAR(r.pull_n[at(PullDirection::minus_z)], 2 * grip, 0.02 * 2 * grip);
  EXPECT_NEAR(r.min_n, 2 * mu * grip, 0.02 * 2 * mu * grip);
  EXPECT_NEAR(r.min_all_n, 2 * mu * grip, 0.02 * 2 * mu * grip);
}

TEST(Stability, HalvingFrictionHalvesLateralPullsAndDoublingTheGripDoublesAll) {
  const StabilityObject box(make_box(40, 40, 40, 2.0));
  const StabilityGrasp g = box_grasp(20);
  const StabilityResult base = grasp_stability(box, g, uncapped());
  const StabilityResult half_mu = grasp_stability(box, g, uncapped(0.5 * mu));
  const StabilityResult double_f = grasp_stability(box, g, uncapped(mu, 2 * grip));
  for (std::size_t k = 0; k < 6; ++k) {
    const double lateral = k < 4 ? 0.5 : 1.0;  // ±Z is the grasp axis: no friction involved
    EXPECT_NEAR(half_mu.pull_n[k], lateral * base.pull_n[k], 1e-6 * base.pull_n[k]) << k;
    EXPECT_NEAR(double_f.pull_n[k], 2 * base.pull_n[k], 1e-6 * base.pull_n[k]) << k;
  }
}

TEST(Stability, PullsAreCappedAndTheCapIsTheDefault) {
  const StabilityObject box(make_box(40, 40, 40, 2.0));
  StabilityOptions o;
  o.threads = 1;
  EXPECT_DOUBLE_EQ(o.pull_cap_n, 30);
  const StabilityResult r = grasp_stability(box, box_grasp(20), o);
  EXPECT_DOUBLE_EQ(r.pull_n[at(PullDirection::plus_z)], 30);  // 2F = 40 N capped
  EXPECT_FALSE(r.unbounded[at(PullDirection::plus_z)]);
  EXPECT_NEAR(r.pull_n[at(PullDirection::plus_x)], 20, 0.4);
}

/// A regular octagonal bar (apothem a, axis world Z, facet normals at multiples of 45°) lying in a
/// V-groove of half-angle α = 45° on finger 1 (below, Z^F1 = +Y world, Y^F1 = +Z world, so
/// X^F1 = −X world is across the groove): the groove's two walls coincide with the facets whose
/// outward normals are (± cos α, −sin α); finger 2 is a flat 10 × 20 mm pad on the top facet.
StabilityGrasp groove_grasp(double a) {
  const double alpha = M_PI / 4;
  StabilityGrasp g;
  g.pads[0].frame = frame_from_z_and_y(Eigen::Vector3d(0, -a * std::sqrt(2.0), 0), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitZ());
  g.pads[0].opening = -Eigen::Vector3d::UnitY();
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d n(side * std::cos(alpha), -std::sin(alpha), 0);  // the facet's outward normal
    const Eigen::Vector3d tangent(-n.y(), n.x(), 0);
    // The wall strip stays 2 mm inside its facet (half-length a·tan 22.5° ≈ 8.3 mm).
    for (double s = -6; s <= 6 + 1e-9; s += 0.5) {
      for (double z = -10; z <= 10 + 1e-9; z += 0.5) {
        const Eigen::Vector3d world = a * n + s * tangent + Eigen::Vector3d(0, 0, z);
        g.pads[0].points.push_back(g.pads[0].frame.apply_inverse(world));
        g.pads[0].normals.push_back(g.pads[0].frame.rotation.transpose() * (-n));
      }
    }
  }
  g.pads[1].frame = frame_from_z_and_y(Eigen::Vector3d(0, a, 0), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
  g.pads[1].points = flat_points(10, 20);
  g.pads[1].opening = Eigen::Vector3d::UnitY();
  return g;
}

TEST(Stability, VGrooveAcrossPullMatchesTheWedgeClosedForm) {
  // Closed form (2D in the groove's cross-section; the bar's flat facets let the normal forces'
  // spread balance any moment about the bar's axis). Pull s across the groove toward the right
  // wall's side: the wall's normal N and friction τ ≤ μN (along the wall, against the motion),
  // the top pad's normal F and friction μF. The pull is perpendicular to the grasp axis, so
  // L_1 = L_2 = F: N sin α − τ cos α = F, s = N cos α + τ sin α + μF. With τ = μN, φ = atan μ:
  // N = F / (sin α − μ cos α) and s = F (cot(α − φ) + μ) (needs α > φ, else the wedge locks).
  // The left wall only adds load along the axis without helping (its push has the wrong sign).
  const double a = 20;
  const double friction = 0.3;
  const double alpha = M_PI / 4;
  std::vector<Eigen::Vector2d> octagon;
  const double circum = a / std::cos(M_PI / 8);
  for (int k = 0; k < 8; ++k) {
    const double phi = M_PI / 8 + k * M_PI / 4;
    octagon.emplace_back(circum * std::cos(phi), circum * std::sin(phi));
  }
  const StabilityObject bar(make_prism(octagon, 60, 2.0));
  const StabilityResult r = grasp_stability(bar, groove_grasp(a), uncapped(friction));
  const double expected = grip * (1 / std::tan(alpha - std::atan(friction)) + friction);
  EXPECT_NEAR(r.pull_n[at(PullDirection::plus_x)], expected, 0.01 * expected);
  EXPECT_NEAR(r.pull_n[at(PullDirection::minus_x)], expected, 0.01 * expected);
  // Along the grasp axis every pull is 2F: one finger's share drops to zero.
  EXPECT_NEAR(r.pull_n[at(PullDirection::plus_z)], 2 * grip, 0.01 * 2 * grip);
  EXPECT_NEAR(r.pull_n[at(PullDirection::minus_z)], 2 * grip, 0.01 * 2 * grip);
  // The groove holds better across than friction alone on flat pads would (2μF).
  EXPECT_GT(r.pull_n[at(PullDirection::plus_x)], 2 * friction * grip * 1.5);
}

TEST(Stability, APadThatCagesTheObjectReportsUnboundedAndCapped) {
  // Finger 1: a flat plate on the face x = −10 of a 20 mm cube plus a wall on the face y = +10:
  // the wall pushes −Y without loading the opening axis, so +Y (= +X^F1) cannot be broken.
  const StabilityObject cube(make_box(20, 20, 20, 1.0));
  StabilityGrasp g = box_grasp(10);
  for (PlacedPad& pad : g.pads) pad.points = flat_points(16, 16);
  g.pads[0].normals.assign(g.pads[0].points.size(), Eigen::Vector3d::UnitZ());
  for (double x = -8; x <= 8 + 1e-9; x += 0.5) {
    for (double z = -8; z <= 8 + 1e-9; z += 0.5) {
      const Eigen::Vector3d world(x, 10, z);
      g.pads[0].points.push_back(g.pads[0].frame.apply_inverse(world));
      g.pads[0].normals.push_back(g.pads[0].frame.rotation.transpose() * -Eigen::Vector3d::UnitY());
    }
  }
  ASSERT_NEAR((g.pads[0].frame.rotation.col(0) - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  StabilityOptions o = uncapped();
  o.pull_cap_n = 30;
  const StabilityResult r = grasp_stability(cube, g, o);
  EXPECT_TRUE(r.unbounded[at(PullDirection::plus_x)]);
  EXPECT_DOUBLE_EQ(r.pull_n[at(PullDirection::plus_x)], 30);
  EXPECT_FALSE(r.unbounded[at(PullDirection::minus_x)]);
  EXPECT_NEAR(r.pull_n[at(PullDirection::minus_x)], 2 * mu * grip, 0.02 * 2 * mu * grip);
  EXPECT_FALSE(r.unbounded[at(PullDirection::plus_z)]);
}

TEST(Stability, SwappingTheFingersGivesTheSameStability) {
  const StabilityObject bar(make_cylinder(15, 60, 128, 1.5));
  // Flat pads on a cylinder across its axis, slightly off-centre so that the directions differ.
  StabilityGrasp g;
  g.pads[0].frame =
      frame_from_z_and_y(Eigen::Vector3d(-15, 0, 3), Eigen::Vector3d::UnitX(), Eigen::Vector3d(0, 0.3, 1).normalized());
  g.pads[1].frame =
      frame_from_z_and_y(Eigen::Vector3d(15, 0, 3), -Eigen::Vector3d::UnitX(), Eigen::Vector3d(0, 0.3, 1).normalized());
  for (PlacedPad& pad : g.pads) {
    pad.points = flat_points(15, 20);
    pad.opening = -pad.frame.rotation.col(2);
  }
  StabilityGrasp swapped = g;
  std::swap(swapped.pads[0], swapped.pads[1]);
  const StabilityResult a = grasp_stability(bar, g, uncapped());
  const StabilityResult b = grasp_stability(bar, swapped, uncapped());
  EXPECT_NEAR(a.min_n, b.min_n, 1e-6 * a.min_n);
  EXPECT_NEAR(a.min_all_n, b.min_all_n, 1e-6 * a.min_all_n);
  // Finger 2's frame has X and Z reversed: +x ↔ −x, +z ↔ −z, ±y the same.
  const std::array<std::size_t, 6> mirror{1, 0, 2, 3, 5, 4};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(a.pull_n[k], b.pull_n[mirror[k]], 1e-6 * a.pull_n[k]) << k;
  EXPECT_GT(a.min_n, 0);
}

TEST(Stability, PadFromAGridCarriesTheSurfaceNormals) {
  std::vector<double> heights;
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 4; ++i) heights.push_back(0.5 * (-3 + 2.0 * i));  // S = 0.5·x over x ∈ [−3, 3]
  }
  const PlacedPad pad = placed_pad_from_grid(RigidTransform{}, 4, 5, 6, 8, heights, 1.0);
  ASSERT_EQ(pad.points.size(), 20U);
  EXPECT_NEAR(pad.points[0].x(), -3, 1e-12);
  EXPECT_NEAR(pad.points[0].z(), 0.5 * -3 + 1.0, 1e-12);
  EXPECT_NEAR(pad.points.back().y(), 4, 1e-12);
  for (const Eigen::Vector3d& n : pad.normals) {
    EXPECT_NEAR((n - Eigen::Vector3d(-0.5, 0, 1).normalized()).norm(), 0, 1e-12);
  }
  EXPECT_NEAR((pad.opening + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_THROW_NAMING((void)placed_pad_from_grid(RigidTransform{}, 4, 4, 6, 8, heights), InvalidInput,
                      "expected 16 heights, got 20");
  EXPECT_THROW_NAMING((void)placed_pad_from_grid(RigidTransform{}, 1, 20, 6, 8, heights), InvalidInput,
                      "2 × 2 grid nodes");
}

TEST(Stability, SignedDistanceAndCentreOfMass) {
  TriangleMesh mesh = make_box(20, 10, 10, 1.0);
  for (Eigen::Vector3d& v : mesh.vertices) v += Eigen::Vector3d(5, -2, 1);
  const StabilityObject box(mesh);
  EXPECT_TRUE(box.closed());
  EXPECT_TRUE(box.warning().empty());
  EXPECT_NEAR((box.centre_of_mass() - Eigen::Vector3d(5, -2, 1)).norm(), 0, 1e-9);
  EXPECT_NEAR(box.signed_distance(Eigen::Vector3d(5, -2, 1)), -5, 1e-9);
  EXPECT_NEAR(box.signed_distance(Eigen::Vector3d(17, -2, 1)), 2, 1e-9);
  // Past an edge and a corner: outside, with the distance to the edge / corner.
  EXPECT_NEAR(box.signed_distance(Eigen::Vector3d(16, 4, 1)), std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(box.signed_distance(Eigen::Vector3d(16, 4, 7)), std::sqrt(3.0), 1e-9);
  EXPECT_LT(box.signed_distance(Eigen::Vector3d(14.9, 2.9, 5.9)), 0);
  // On an edge, the contact normal follows the pad: a pad facing −X touches the +X face.
  const StabilityObject::Query q = box.query(Eigen::Vector3d(15.2, 3.2, 1), -Eigen::Vector3d::UnitX());
  EXPECT_NEAR((q.normal - Eigen::Vector3d::UnitX()).norm(), 0, 1e-9);
  // An open mesh: the area centroid stands in, with a warning.
  TriangleMesh open = mesh;
  open.faces.pop_back();
  const StabilityObject opened(open);
  EXPECT_FALSE(opened.closed());
  EXPECT_FALSE(opened.warning().empty());
  EXPECT_NEAR((opened.centre_of_mass() - Eigen::Vector3d(5, -2, 1)).norm(), 0, 0.2);
}

TEST(Stability, HintedQueriesGiveTheSameDistanceAndNormal) {
  // On a box (edges and corners: equally near faces) every hint gives the unhinted answer.
  const StabilityObject box(make_box(20, 10, 10, 1.0));
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-14, 14);
  const Eigen::Vector3d pad = Eigen::Vector3d(-1, 0.3, 0.2).normalized();
  std::size_t last = StabilityObject::no_hint;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p(u(rng), 0.6 * u(rng), 0.6 * u(rng));
    const StabilityObject::Query plain = box.query(p, pad);
    for (const std::size_t hint : {last, plain.face, std::size_t{3}, StabilityObject::no_hint}) {
      const StabilityObject::Query q = box.query(p, pad, hint);
      ASSERT_EQ(q.signed_distance_mm, plain.signed_distance_mm) << p.transpose();
      EXPECT_NEAR((q.normal - plain.normal).norm(), 0, 1e-12) << p.transpose();
      std::size_t face = 0;
      EXPECT_EQ(box.signed_distance(p, hint, &face), plain.signed_distance_mm);
      EXPECT_EQ(face, q.face);
    }
    last = plain.face;
  }
}

TEST(Stability, OptionsAreValidated) {
  const StabilityObject box(make_box(40, 40, 40, 4.0));
  const StabilityGrasp g = box_grasp(20);
  StabilityOptions o;
  o.friction = -0.1;
  EXPECT_THROW_NAMING((void)grasp_stability(box, g, o), InvalidInput, "friction", "-0.1");
  o = {};
  o.cone_edges = 6;
  EXPECT_THROW_NAMING((void)grasp_stability(box, g, o), InvalidInput, "cone_edges", "got 6");
  o = {};
  o.grip_force_n = 0;
  EXPECT_THROW_NAMING((void)grasp_stability(box, g, o), InvalidInput, "grip_force_n");
  RobustnessOptions ro;
  ro.samples = -1;
  EXPECT_THROW_NAMING((void)grasp_robustness(box, g, {}, ro), InvalidInput, "robustness samples", "got -1");
  StabilityGrasp bad = g;
  bad.pads[1].normals.resize(3);
  EXPECT_THROW_NAMING((void)grasp_stability(box, bad, {}), InvalidInput, "finger 2's pad has 3 normals");
}

TEST(Stability, AFingerTouchingNothingHoldsNothing) {
  const StabilityObject box(make_box(40, 40, 40, 2.0));
  StabilityGrasp g = box_grasp(20);
  g.pads[1].frame.translation.x() += 5;  // 5 mm off the face, beyond c = 1 mm
  const StabilityResult r = grasp_stability(box, g, uncapped());
  EXPECT_EQ(r.contacts[1], 0U);
  EXPECT_DOUBLE_EQ(r.min_all_n, 0);
  EXPECT_TRUE(r.infeasible[0]);
}

TEST(Robustness, WithoutPerturbationEverySampleIsTheNominalGrasp) {
  const StabilityObject bar(make_cylinder(15, 60, 128, 1.5));
  StabilityGrasp g = box_grasp(15);
  const StabilityResult nominal = grasp_stability(bar, g, uncapped());
  RobustnessOptions ro;
  ro.samples = 4;
  ro.sigma_mm = 0;
  ro.sigma_deg = 0;
  const RobustnessResult r = grasp_robustness(bar, g, uncapped(), ro);
  ASSERT_EQ(r.min_n.size(), 4U);
  for (const double v : r.min_n) EXPECT_NEAR(v, nominal.min_n, 1e-6 * nominal.min_n);
  EXPECT_DOUBLE_EQ(r.hold_fraction, 1.0);
}

TEST(Robustness, IdenticalForAnyThreadCountAndReproducibleForASeed) {
  const StabilityObject bar(make_cylinder(15, 60, 128, 1.5));
  const StabilityGrasp g = box_grasp(15);
  RobustnessOptions ro;
  ro.samples = 12;
  StabilityOptions one;
  one.threads = 1;
  StabilityOptions three;
  three.threads = 3;
  const RobustnessResult a = grasp_robustness(bar, g, one, ro);
  const RobustnessResult b = grasp_robustness(bar, g, three, ro);
  const RobustnessResult c = grasp_robustness(bar, g, three, ro);
  EXPECT_EQ(a.min_n, b.min_n);
  EXPECT_EQ(b.min_n, c.min_n);
  EXPECT_EQ(a.hold_fraction, b.hold_fraction);
  ro.seed = 2;
  const RobustnessResult d = grasp_robustness(bar, g, three, ro);
  EXPECT_NE(a.min_n, d.min_n);
  // Summary statistics agree with the samples.
  double mean = 0;
  for (const double v : a.min_n) mean += v / 12;
  EXPECT_NEAR(a.mean_min_n, mean, 1e-9);
  std::vector<double> sorted = a.min_n;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_GE(a.p10_min_n, sorted.front());
  EXPECT_LE(a.p10_min_n, sorted[6]);  // at most the median
  for (const double v : a.min_n) {
    EXPECT_GE(v, 0);
    EXPECT_LE(v, 30);
  }
}

TEST(Robustness, FlatPadsOnACylinderLoseHoldUnderLargeTurns) {
  // A 3° turn barely matters on a 30 mm cylinder with c = 1 mm; 20° about the grasp's lateral axes
  // tilts the flat pads off the line contact and the hold must not improve.
  const StabilityObject bar(make_cylinder(15, 60, 128, 1.5));
  const StabilityGrasp g = box_grasp(15);
  RobustnessOptions small;
  small.samples = 8;
  RobustnessOptions large = small;
  large.sigma_deg = 20;
  large.sigma_mm = 4;
  const RobustnessResult a = grasp_robustness(bar, g, {}, small);
  const RobustnessResult b = grasp_robustness(bar, g, {}, large);
  EXPECT_LE(b.mean_min_n, a.mean_min_n + 1e-9);
}

}  // namespace
}  // namespace tipforge
