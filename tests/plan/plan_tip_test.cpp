// PlanTip builders: the printed surface of design.json tips (clamp, the solid stage's pad shift),
// the flat baseline, tips recovered from STL by ray casting, and γ against the fit's definition.

#include "expect_error.hpp"
#include "plan_internal.hpp"
#include "plan_test_support.hpp"
#include "tipforge/fit/surface_fit.hpp"
#include "tipforge/geometry/kd_tree.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/solid/solid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace tipforge {
namespace {

using plan_testing::baxter_mount;
using plan_testing::bundled_design;
using plan_testing::bundled_tip;
using plan_testing::BundledDesign;

BezierPatch saddle(const PadSize& pad = {}) {
  Eigen::Matrix4d h;
  h << 2.0, 0.5, 0.5, 2.0,   //
      0.4, -0.6, -0.6, 0.4,  //
      0.4, -0.6, -0.6, 0.4,  //
      2.0, 0.5, 0.5, 2.0;
  return BezierPatch::from_heights(pad, h);
}

TEST(PlanTip, PatchTipIsTheClampedFitSurfaceOnTheFitGrid) {
  const BezierPatch patch = saddle();
  const PlanTip tip = plan_tip_from_patch("s", patch, 10.0, baxter_mount(), PlanTipOptions{0.25, 0.2});
  const SurfaceSamples tau = discretise_surface(patch, 0.25);
  ASSERT_EQ(tip.sample_count(), tau.points.size());
  EXPECT_EQ(tip.count_x, tau.count_u);
  EXPECT_EQ(tip.count_y, tau.count_v);
  const std::vector<Eigen::Vector3d> samples = tip.samples();
  for (std::size_t k = 0; k < samples.size(); k += 97) {
    EXPECT_NEAR((samples[k] - tau.points[k]).norm(), 0.0, 1e-9);
  }
  for (const double x : {-7.5, -3.1, 0.0, 2.2, 7.5}) {
    for (const double y : {-10.0, -4.4, 0.3, 9.9}) EXPECT_NEAR(tip.height_at(x, y), patch.height_at(x, y), 0.01);
  }
  EXPECT_FALSE(tip.flat);
  // Heights beyond ±h/2 are printed flat at the limit.
  Eigen::Matrix4d steep = Eigen::Matrix4d::Constant(8.0);
  steep(1, 1) = steep(1, 2) = steep(2, 1) = steep(2, 2) = 0.0;
  const PlanTip clamped = plan_tip_from_patch("c", BezierPatch::from_heights(PadSize{}, steep), 10.0, baxter_mount());
  EXPECT_LE(clamped.max_height(), 5.0 + 1e-12);
  EXPECT_NEAR(clamped.height_at(-7.5, -10), 5.0, 1e-12);
}

TEST(PlanTip, FlatTipAndItsBody) {
  const MountTemplate& mount = baxter_mount();
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, mount);
  EXPECT_TRUE(flat.flat);
  EXPECT_EQ(flat.pad_shift_mm, 0.0);
  EXPECT_NEAR(flat.height_at(1, 2), 0.0, 0.0);
  const MountGeometry g = mount_geometry(mount);
  EXPECT_NEAR(flat.body_box_tip.max().y(), g.front_y, 1e-12);
  EXPECT_NEAR(flat.body_front_z_mm, g.front_y - mount.fingertip_to_tip.translation.y(), 1e-12);
  EXPECT_LT(flat.body_front_z_mm, 0.0);
}

TEST(PlanTip, PadShiftIsTheSolidStages) {
  const BundledDesign& b = bundled_design();
  for (const SolidStageTip& printed : b.solids.tips) {
    const PlanTip tip = bundled_tip(printed.name);
    EXPECT_NEAR(tip.pad_shift_mm, printed.solid.pad_shift_mm, 1e-9) << printed.name;
    EXPECT_NEAR((tip.fingertip_to_tip.translation - printed.solid.fingertip_to_tip.translation).norm(), 0.0, 1e-9)
        << printed.name;
  }
}

TEST(PlanTip, StlTipRecoversThePrintedSurface) {
  const BundledDesign& b = bundled_design();
  for (const SolidStageTip& printed : b.solids.tips) {
    const PlanTip planned = bundled_tip(printed.name);
    const TriangleMesh stl = load_mesh(printed.stl).mesh;
    StlPadReference reference;
    reference.offset_mm = printed.solid.pad_shift_mm;
    const PlanTip read = plan_tip_from_stl(printed.name, printed.stl.string(), stl, baxter_mount(), b.design.pad,
                                           b.design.depth_mm, reference);
    ASSERT_EQ(read.sample_count(), planned.sample_count());
    std::vector<double> error;
    for (std::size_t k = 0; k < read.heights.size(); ++k)
      error.push_back(std::abs(read.heights[k] - planned.heights[k]));
    std::sort(error.begin(), error.end());
    // Within the print resolution: the STL is the printed pad triangulated on a 0.2 mm grid (float).
    // The largest errors are at the pad's kinks inside a print cell (where the clamp to the
    // members' height range meets a steep rim: slope ≈ 3 over half a 0.2 mm cell); half the nodes
    // agree to 0.02 mm, 99 % to 0.15 mm (measured 0.09–0.10 mm).
    EXPECT_LT(error.back(), 0.35) << printed.name;
    EXPECT_LT(error[error.size() * 99 / 100], 0.15) << printed.name;
    EXPECT_LT(error[error.size() / 2], 0.02) << printed.name;
    EXPECT_NEAR(read.pad_shift_mm, planned.pad_shift_mm, 1e-12);
    EXPECT_NEAR((read.body_box_tip.min() - planned.body_box_tip.min()).norm(), 0.0, 1e-3) << printed.name;
    const bool sunk = planned.body_box_tip.max().y() < mount_geometry(baxter_mount()).front_y - 1e-9;
    if (!sunk) {
      EXPECT_NEAR((read.body_box_tip.max() - planned.body_box_tip.max()).norm(), 0.0, 1e-3) << printed.name;
      continue;
    }
    // A pad sunk into the body (docs/mounts.md, step 4): both boxes stand under the pad's lowest
    // point, the designed one at the cut's lowest level, the STL's at its highest vertex below that
    // point; across and along they agree.
    const double lowest_y = planned.fingertip_to_tip.translation.y() + planned.min_height();
    EXPECT_LT(read.body_box_tip.max().y(), lowest_y) << printed.name;
    EXPECT_LT(planned.body_box_tip.max().y(), lowest_y) << printed.name;
    EXPECT_GE(read.body_box_tip.max().y(), planned.body_box_tip.max().y() - 1e-3) << printed.name;
    EXPECT_NEAR(read.body_box_tip.max().x(), planned.body_box_tip.max().x(), 1e-3) << printed.name;
    EXPECT_NEAR(read.body_box_tip.max().z(), planned.body_box_tip.max().z(), 1e-3) << printed.name;
  }
}

TEST(PlanTip, StlTipErrors) {
  // A box that covers only part of the pad: rays miss.
  const TriangleMesh small = make_box(4, 4, 4);
  EXPECT_THROW_NAMING((void)plan_tip_from_stl("x", "small.stl", small, baxter_mount(), PadSize{}, 10.0), InvalidInput,
                      "small.stl", "no pad surface under");
  StlPadReference bad;
  bad.offset_mm = std::nan("");
  EXPECT_THROW_NAMING((void)plan_tip_from_stl("x", "x.stl", small, baxter_mount(), PadSize{}, 10.0, bad), InvalidInput,
                      "x.stl", "pad offset is not finite");
}

/// The 3-D nearest τ node by brute force, ties to the lowest index.
std::size_t brute_nearest(const PlanTip& tip, const Eigen::Vector3d& p) {
  const std::vector<Eigen::Vector3d> nodes = tip.samples();
  std::size_t best = 0;
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    if ((nodes[k] - p).squaredNorm() < (nodes[best] - p).squaredNorm()) best = k;
  }
  return best;
}

TEST(PlanTip, NearestNodeSearchIsExactWithTiesOffThePadAndFarAway) {
  // A tall saddle clamped to ±h/2 (plateaus: many equally near nodes) and the flat tip (every
  // node at one height: exact ties between rows and columns).
  BezierPatch tall = saddle();
  Eigen::Matrix4d h;
  h << 9.0, 0.5, 0.5, 9.0,  //
      0.4, -9, -9, 0.4,     //
      0.4, -9, -9, 0.4,     //
      9.0, 0.5, 0.5, 9.0;
  tall = BezierPatch::from_heights(PadSize{}, h);
  const PlanTip clamped = plan_tip_from_patch("t", tall, 4.0, baxter_mount(), PlanTipOptions{0.5, 0.2});
  const PlanTip flat = flat_plan_tip(PadSize{}, 10.0, baxter_mount());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-12, 12);  // beyond the 15 × 20 mm pad too
  std::uniform_real_distribution<double> uy(-14, 14);
  std::uniform_real_distribution<double> uz(-15, 15);
  for (const PlanTip* tip : {&clamped, &flat}) {
    const std::vector<Eigen::Vector3d> nodes = tip->samples();
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
      ASSERT_EQ(tip->index->nearest_index(p.x(), p.y(), p.z()), brute_nearest(*tip, p)) << p.transpose();
    }
    // Midway between nodes (two, four equally near nodes) and on nodes.
    for (std::size_t k = 0; k + 1 < nodes.size(); k += 37) {
      const Eigen::Vector3d mid = 0.5 * (nodes[k] + nodes[k + 1]) + Eigen::Vector3d(0, 0, 0.3);
      ASSERT_EQ(tip->index->nearest_index(mid.x(), mid.y(), mid.z()), brute_nearest(*tip, mid)) << k;
      ASSERT_EQ(tip->index->nearest_index(nodes[k].x(), nodes[k].y(), nodes[k].z()), k);
    }
  }
}

TEST(PlanTip, GammaIsTheFitsDifferenceAndNearestNodesAreExact) {
  const BezierPatch patch = saddle();
  const PlanTip tip = plan_tip_from_patch("s", patch, 10.0, baxter_mount(), PlanTipOptions{0.25, 0.2});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-7.5, 7.5);
  std::uniform_real_distribution<double> uy(-10, 10);
  std::uniform_real_distribution<double> uz(-5, 5);
  std::vector<Eigen::Vector3d> area;
  for (int k = 0; k < 800; ++k) area.emplace_back(ux(rng), uy(rng), uz(rng));
  // Nearest nodes agree with a k-d tree over τ (the heights stay within ±h/2, so no clamping).
  const KdTree tree(tip.samples());
  for (const Eigen::Vector3d& p : area) {
    EXPECT_EQ(tip.index->nearest_index(p.x(), p.y(), p.z()), tree.nearest(p).index);
  }
  // γ(τ, C) is eq. 9's surface_difference at the same resolution.
  EXPECT_NEAR(plan_detail::gamma(tip, area), surface_difference(patch, area, 0.25), 1e-9);
  // The bounded version stops early with a lower bound, and is exact below the limit.
  const double g = plan_detail::gamma(tip, area);
  const plan_detail::BoundedGamma low = plan_detail::gamma_bounded(tip, area, 0.5 * g);
  EXPECT_FALSE(low.exact);
  EXPECT_GT(low.value, 0.5 * g);
  EXPECT_LE(low.value, g + 1e-12);
  const plan_detail::BoundedGamma high = plan_detail::gamma_bounded(tip, area, 2 * g);
  EXPECT_TRUE(high.exact);
  EXPECT_NEAR(high.value, g, 1e-9);
  // More area points than τ nodes: the mean runs over τ.
  const PlanTip coarse = plan_tip_from_patch("s", patch, 10.0, baxter_mount(), PlanTipOptions{2.5, 0.2});
  ASSERT_LT(coarse.sample_count(), area.size());
  EXPECT_NEAR(plan_detail::gamma(coarse, area), surface_difference(patch, area, 2.5), 1e-9);
}

TEST(PlanTip, NearestNodeRoundsAsLroundDoes) {
  // Halves away from zero, the doubles just below and above them, integers, negatives, the clamp
  // and values past the fast path's range, against the expression the index used before.
  const auto reference = [](double v, int n) { return std::clamp(static_cast<int>(std::lround(v)), 0, n - 1); };
  std::vector<double> values{0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, 30.5, 1e9, -1e9, 2e9, 1073741824.0};
  for (const double h : {0.5, 1.5, 2.5, 17.5, 51.5, -0.5, -3.5}) {
    values.push_back(std::nextafter(h, -HUGE_VAL));
    values.push_back(std::nextafter(h, HUGE_VAL));
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-5, 60);
  for (int k = 0; k < 100000; ++k) values.push_back(u(rng));
  for (const double v : values) {
    for (const int n : {1, 31, 52}) ASSERT_EQ(plan_detail::nearest_node(v, n), reference(v, n)) << v << " " << n;
  }
}

TEST(PlanTip, DefaultResolutionGrowsWithThePadUpToHalfTheCloudSpacing) {
  EXPECT_DOUBLE_EQ(default_tau_resolution(PadSize{15, 20}), 0.5);  // Baxter's pad
  EXPECT_DOUBLE_EQ(default_tau_resolution(PadSize{5, 5}), 0.5);    // never finer than 0.5 mm
  EXPECT_NEAR(default_tau_resolution(PadSize{17.5, 18.5}), 0.5 * std::sqrt(17.5 * 18.5 / 300.0), 1e-12);
  EXPECT_GT(default_tau_resolution(PadSize{17.5, 18.5}), 0.5);
  EXPECT_DOUBLE_EQ(default_tau_resolution(PadSize{22, 38}), 0.75);  // 0.84 capped
  // The builders use it when no spacing is given, and the given one otherwise.
  const PlanTip wide = flat_plan_tip(PadSize{22, 38}, 6.0, baxter_mount());
  EXPECT_DOUBLE_EQ(wide.resolution_mm, 0.75);
  EXPECT_EQ(wide.count_x, 31);
  EXPECT_EQ(wide.count_y, 52);
  const PlanTip fine = flat_plan_tip(PadSize{22, 38}, 6.0, baxter_mount(), PlanTipOptions{0.5, 0.2});
  EXPECT_EQ(fine.sample_count(), 45U * 77U);
  EXPECT_DOUBLE_EQ(flat_plan_tip(PadSize{15, 20}, 10.0, baxter_mount()).resolution_mm, 0.5);
}

TEST(PlanTip, GapFloorsNeverExceedTheNearestNodesGapAndBoundedGammaIsExact) {
  // A steep clamped saddle (plateaus, slopes up to ~3) on the 2F-85's pad and the Baxter saddle;
  // queries over and beyond the pad, near the surface and far from it.
  Eigen::Matrix4d h;
  h << 9.0, 0.5, 0.5, 9.0,  //
      0.4, -9, -9, 0.4,     //
      0.4, -9, -9, 0.4,     //
      9.0, 0.5, 0.5, 9.0;
  const PlanTip steep = plan_tip_from_patch("t", BezierPatch::from_heights(PadSize{22, 38}, h), 6.0, baxter_mount(),
                                            PlanTipOptions{0.5, 0.2});
  const PlanTip curved = plan_tip_from_patch("s", saddle(), 10.0, baxter_mount(), PlanTipOptions{});
  std::mt19937_64 rng(23);
  std::normal_distribution<double> gap(0.0, 3.0);
  for (const PlanTip* tip : {&steep, &curved}) {
    const TipSurfaceIndex& index = *tip->index;
    std::uniform_real_distribution<double> ux(-0.6 * tip->pad.width_mm, 0.6 * tip->pad.width_mm);
    std::uniform_real_distribution<double> uy(-0.6 * tip->pad.length_mm, 0.6 * tip->pad.length_mm);
    std::size_t positive = 0;
    for (int k = 0; k < 20000; ++k) {
      const double x = ux(rng);
      const double y = uy(rng);
      const double z = tip->height_at(x, y) + gap(rng);
      const double g = index.gap_floor(x, y, z, index.under_index(x, y));
      const double dz = z - index.z[index.nearest_index(x, y, z)];
      ASSERT_GE(g, 0.0);
      // As computed: the floor's square never exceeds the term γ sums.
      ASSERT_LE(g * g, dz * dz) << tip->name << " at " << x << ", " << y << ", " << z;
      positive += g > 0.5 * std::abs(dz) ? 1 : 0;
    }
    // Not vacuous: many floors are at least half the gap (most on the gentle saddle).
    EXPECT_GT(positive, tip == &steep ? 6000U : 10000U) << tip->name;
    // γ with a limit (both orders) is exact and equal to the unlimited γ, to the bit in index
    // order, whenever that is within the limit; above it, a lower bound.
    std::uniform_real_distribution<double> uz(-3, 3);
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<Eigen::Vector3d> area;
      const double tilt = uz(rng);
      for (int k = 0; k < 150; ++k) {
        const double x = 0.5 * ux(rng);
        const double y = 0.5 * uy(rng);
        area.emplace_back(x, y, tip->height_at(x, y) + 0.3 * tilt * x + 0.5 * gap(rng));
      }
      const double g = plan_detail::gamma(*tip, area);
      for (const double f : {0.5, 0.999, 1.001, 2.0}) {
        const plan_detail::BoundedGamma by_index =
            plan_detail::gamma_bounded(*tip, area, f * g, 0.0, plan_detail::GammaOrder::index);
        const plan_detail::BoundedGamma fast = plan_detail::gamma_bounded(*tip, area, f * g);
        EXPECT_EQ(by_index.exact, f > 1) << trial << " " << f;
        EXPECT_EQ(fast.exact, f > 1) << trial << " " << f;
        if (f > 1) {
          EXPECT_EQ(by_index.value, g);
          EXPECT_NEAR(fast.value, g, 1e-12 * g);
        } else {
          EXPECT_GT(by_index.value, f * g);
          EXPECT_LE(by_index.value, g * (1 + 1e-12));
          EXPECT_GT(fast.value, f * g);
          EXPECT_LE(fast.value, g * (1 + 1e-12));
        }
      }
    }
  }
}

TEST(PlanTip, PrintedPadTipFollowsThePrintedSurfaceAndCountsContactsOnItsSupport) {
  // A flat surface whose support is the half x < 0 of the pad, measured at z = 0.
  const PadSize pad;
  std::vector<std::uint8_t> mask;
  const PadSupport whole(pad, 0.25, 0, 0);
  for (int j = 0; j < whole.count_y(); ++j) {
    for (int i = 0; i < whole.count_x(); ++i) mask.push_back(whole.node_x(i) <= 0 ? 1 : 0);
  }
  const PadSupport half(pad, 0.25, mask, 0, 0);
  const PrintedPad printed = make_printed_pad(BezierPatch(pad), half);
  const PlanTip tip = plan_tip_from_printed_pad("half", printed, 10.0, baxter_mount(), PlanTipOptions{0.5, 0.2});
  ASSERT_TRUE(tip.support);
  EXPECT_TRUE(tip.on_support(-3, 0));
  EXPECT_FALSE(tip.on_support(3, 0));
  for (const Eigen::Vector3d& q : tip.samples()) EXPECT_DOUBLE_EQ(q.z(), printed.height_at(q.x(), q.y()));
  // Both pads flat on the faces of a 60 mm box: every pad node touches, half of them on the support.
  const PlanObject box(make_box(60, 60, 60), "box");
  const Grasp grasp{{0, 0, -30}, {0, 0, 30}, {0, 0, -1}, {0, 0, 1}, {1, 0, 0}, "faces", false};
  PlanOptions options;
  options.min_opening_mm = 10;
  options.max_opening_mm = 100;
  const PlanTip flat = flat_plan_tip(pad, 10.0, baxter_mount());
  const GraspPlan plan = evaluate_grasp(box, tip, flat, grasp, nullptr, options);
  EXPECT_GT(plan.fingers[0].contact_fraction, 0.95);
  EXPECT_NEAR(plan.fingers[0].designed_contact_fraction, 0.5, 0.05);
  EXPECT_DOUBLE_EQ(plan.fingers[1].designed_contact_fraction, 1.0);  // no support: all designed
  EXPECT_DOUBLE_EQ(plan.antipodal_tolerance, options.antipodal_tolerance);
}

TEST(PlanTip, OffsetAndResidualsAreTakenOnTheSupport) {
  // A saddle measured only over |x| ≤ 3, |y| ≤ 4 mm; the object follows S + 0.7 over the whole pad,
  // so off the support (where the printed pad falls away from S) the object stands clear of the pad.
  const BezierPatch patch = saddle();
  std::vector<Eigen::Vector3d> member;
  std::vector<Eigen::Vector3d> area;
  for (double y = -9.75; y <= 9.75; y += 0.5) {
    for (double x = -7.25; x <= 7.25; x += 0.5) {
      area.emplace_back(x, y, patch.height_at(x, y) + 0.7);
      if (std::abs(x) <= 3 && std::abs(y) <= 4) member.emplace_back(x, y, patch.height_at(x, y));
    }
  }
  const PlanTip tip = plan_tip_from_printed_pad("saddle", make_printed_pad(patch, compute_pad_support({member}, {})),
                                                10.0, baxter_mount(), PlanTipOptions{0.25, 0.2});
  const plan_detail::PlacedResiduals on = plan_detail::placed_residuals(tip, area, 0.7);
  EXPECT_GE(on.supported_points, member.size());
  EXPECT_LT(on.supported_points, area.size() / 2);
  // On the support the printed pad is S (up to the tip grid's bilinear interpolation).
  EXPECT_LT(on.rms_mm, 0.01);
  EXPECT_LT(on.shape_rms_mm, 0.01);
  const double placed =
      plan_detail::pad_offset(tip, area, PadPlacement::pressed, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(placed, 0.7, 0.01);
  // Over every point the object stands well clear of the pad on average: counting those points
  // would move δ toward the object and spoil both residuals.
  double mean = 0;
  for (const Eigen::Vector3d& p : area) mean += p.z() - tip.height_at(p.x(), p.y());
  EXPECT_GT(mean / static_cast<double>(area.size()), 0.7 + 0.3);
  // The slab clamp has no support: every point counts.
  const PlanTip whole = plan_tip_from_patch("saddle", patch, 10.0, baxter_mount(), PlanTipOptions{0.25, 0.2});
  EXPECT_EQ(plan_detail::placed_residuals(whole, area, 0.7).supported_points, area.size());
}

TEST(PlanTip, PatchTipIsThePrintedPadOfTheSlabClamp) {
  const BezierPatch patch = saddle();
  const PlanTip from_patch = plan_tip_from_patch("s", patch, 4.0, baxter_mount());
  const PlanTip slab = plan_tip_from_printed_pad("s", make_printed_pad(patch, PadSupport(patch.pad(), 0.5, -2.0, 2.0)),
                                                 4.0, baxter_mount());
  EXPECT_EQ(from_patch.heights, slab.heights);
  EXPECT_EQ(from_patch.pad_shift_mm, slab.pad_shift_mm);
  EXPECT_FALSE(from_patch.support);
}

}  // namespace
}  // namespace tipforge
