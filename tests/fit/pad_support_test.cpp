// The support of a primitive on the pad and the printed pad rule (issue 13).

#include "tipforge/fit/pad_support.hpp"
#include "expect_error.hpp"
#include "fit_test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace tipforge {
namespace {

using fit_testing::test_pad;

constexpr double pi = 3.14159265358979323846;

/// Points on a square lattice of `spacing` inside the disc of `radius` around (cx, cy), at
/// z = height(x, y) (0 without one).
std::vector<Eigen::Vector3d> disc_points(double cx, double cy, double radius, double spacing,
                                         const BezierPatch* height = nullptr) {
  std::vector<Eigen::Vector3d> out;
  for (double y = cy - radius; y <= cy + radius; y += spacing) {
    for (double x = cx - radius; x <= cx + radius; x += spacing) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
      out.emplace_back(x, y, height ? height->height_at(x, y) : 0.0);
    }
  }
  return out;
}

/// A bowl that leaves the ±5 mm slab at the pad's corners: S = 0.06·(x² + y²) − 1.
BezierPatch bowl() {
  // Bicubic control heights of a quadratic: exact on the uniform grid.
  Eigen::Matrix4d z;
  const double w = test_pad.width_mm, l = test_pad.length_mm;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      // x² on [−w/2, w/2] in Bernstein form: coefficients (w²/4, −w²/12, −w²/12, w²/4).
      const double cx = (i == 0 || i == 3) ? w * w / 4 : -w * w / 12;
      const double cy = (j == 0 || j == 3) ? l * l / 4 : -l * l / 12;
      z(i, j) = 0.06 * (cx + cy) - 1.0;
    }
  }
  return BezierPatch::from_heights(test_pad, z);
}

TEST(PadSupport, DiscOfPointsCoversTheDiscPlusCoverageAndDilation) {
  const auto points = disc_points(1.0, -2.0, 3.0, 0.5);
  SupportOptions options;
  options.coverage_radius_mm = 0.5;
  options.dilation_mm = 0.5;
  const PadSupport support = compute_pad_support({points}, test_pad, options);
  const double expected = pi * 4.0 * 4.0 / (test_pad.width_mm * test_pad.length_mm);
  // The lattice's outline reaches 2.9–3 mm, so the covered disc is 3.9–4 mm.
  EXPECT_NEAR(support.fraction(), expected, 0.15 * expected);
  EXPECT_TRUE(support.contains(1.0, -2.0));
  EXPECT_TRUE(support.contains(1.0 + 3.4, -2.0));
  EXPECT_FALSE(support.contains(1.0 + 4.5, -2.0));
  // Distances grow with the distance to the disc of radius ≈ 4 mm.
  EXPECT_NEAR(support.distance_mm(1.0 + 6.0, -2.0), 2.0, 0.3);
  EXPECT_NEAR(support.distance_mm(1.0, -2.0 + 7.0), 3.0, 0.3);
  EXPECT_EQ(support.distance_mm(1.0, -2.0), 0.0);
}

TEST(PadSupport, SparseSamplesLeaveNoHoles) {
  // Points 0.5 mm apart (the job's default sampling) cover every node between them.
  const auto points = disc_points(0.0, 0.0, 5.0, 0.5);
  SupportOptions options;
  options.dilation_mm = 0;
  const PadSupport support = compute_pad_support({points}, test_pad, options);
  for (int j = 0; j < support.count_y(); ++j) {
    for (int i = 0; i < support.count_x(); ++i) {
      const double r = std::hypot(support.node_x(i), support.node_y(j));
      if (r < 4.9) {
        EXPECT_TRUE(support.supported(i, j)) << "hole at r = " << r;
      }
      if (r > 5.6) {
        EXPECT_FALSE(support.supported(i, j)) << "covered at r = " << r;
      }
    }
  }
}

TEST(PadSupport, RowsRoundTripAndBadRowsAreNamed) {
  const PadSupport support = compute_pad_support({disc_points(-3.0, 4.0, 2.0, 0.5)}, test_pad);
  const std::vector<std::string> rows = support.rows();
  const PadSupport back = PadSupport::from_rows(test_pad, 0.25, rows, support.low_mm(), support.high_mm(),
                                                "design.json: tips[0].support.rows");
  EXPECT_EQ(back.mask(), support.mask());
  EXPECT_DOUBLE_EQ(back.distance_mm(3.0, -5.0), support.distance_mm(3.0, -5.0));
  std::vector<std::string> short_row = rows;
  short_row[3].pop_back();
  EXPECT_THROW_NAMING((void)PadSupport::from_rows(test_pad, 0.25, short_row, 0, 1, "support.rows"), InvalidInput,
                      "support.rows[3]", "characters");
  std::vector<std::string> bad_char = rows;
  bad_char[0][0] = 'x';
  EXPECT_THROW_NAMING((void)PadSupport::from_rows(test_pad, 0.25, bad_char, 0, 1, "support.rows"), InvalidInput,
                      "support.rows[0]", "'0' and '1'");
  EXPECT_THROW_NAMING(
      (void)PadSupport::from_rows(test_pad, 0.25, std::vector<std::string>(rows.begin(), rows.end() - 1), 0, 1, "rows"),
      InvalidInput, "rows", "rows");
}

TEST(PadSupport, BadOptionsAreNamed) {
  SupportOptions options;
  options.coverage_radius_mm = 0;
  EXPECT_THROW_NAMING((void)compute_pad_support({disc_points(0, 0, 1, 0.5)}, test_pad, options), InvalidInput,
                      "coverage_radius_mm");
  options = {};
  options.dilation_mm = -1;
  EXPECT_THROW_NAMING((void)compute_pad_support({disc_points(0, 0, 1, 0.5)}, test_pad, options), InvalidInput,
                      "dilation_mm");
  options = {};
  options.resolution_mm = 0;
  EXPECT_THROW_NAMING((void)compute_pad_support({disc_points(0, 0, 1, 0.5)}, test_pad, options), InvalidInput,
                      "resolution_mm");
  EXPECT_THROW_NAMING((void)make_printed_pad(bowl(), PadSupport(test_pad, 0.25, -5, 5), PrintedPadOptions{0.0}),
                      InvalidInput, "falloff_mm");
  EXPECT_THROW_NAMING((void)PadSupport(test_pad, 0.25, 1, -1), InvalidInput, "low_mm <= high_mm");
  EXPECT_THROW_NAMING((void)make_printed_pad(bowl(), PadSupport(PadSize{15, 21}, 0.25, -5, 5)), InvalidInput, "pad");
  const std::vector<Eigen::Vector3d> off_pad = {{20, 0, 0}, {0, 30, 0}};
  EXPECT_THROW_NAMING((void)compute_pad_support({off_pad}, test_pad), InvalidInput, "no member point");
}

TEST(PrintedPad, FollowsTheFitWithinTheMeasuredRangeAndFallsToItsDeepestLevel) {
  const BezierPatch surface = bowl();
  // The members measured the bowl itself over a disc around (2, 1), up to ≈ 1.2 mm high.
  const auto points = disc_points(2.0, 1.0, 3.0, 0.5, &surface);
  const PadSupport support = compute_pad_support({points}, test_pad);
  const PrintedPad printed = make_printed_pad(surface, support);
  EXPECT_NEAR(support.low_mm(), -1.0, 1e-9);  // the bowl's bottom (0, 0) is a lattice point
  EXPECT_NEAR(printed.floor_mm, -1.0, 1e-9);  // and a node of the support
  EXPECT_NEAR(support.high_mm(), 0.06 * ((2 + 2.5) * (2 + 2.5) + (1 + 1.5) * (1 + 1.5)) - 1.0, 0.3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-7.5, 7.5), uy(-10, 10);
  std::size_t equal = 0, on_support = 0;
  for (int k = 0; k < 5000; ++k) {
    const double x = ux(rng), y = uy(rng);
    const double p = printed.height_at(x, y);
    EXPECT_GE(p, support.low_mm() - 1e-12);
    EXPECT_LE(p, support.high_mm() + 1e-12);
    if (support.contains(x, y)) {
      ++on_support;
      EXPECT_EQ(p, std::clamp(surface.height_at(x, y), support.low_mm(), support.high_mm()));
      if (p == surface.height_at(x, y)) ++equal;
    } else if (support.distance_mm(x, y) >= printed.falloff_mm) {
      EXPECT_DOUBLE_EQ(p, printed.floor_mm);
    }
  }
  // The dilated rim lies up to 1 mm beyond the measured disc, where the bowl rises past H.
  EXPECT_GT(static_cast<double>(equal), 0.6 * static_cast<double>(on_support));
  // Every member point is at least as close to P as to S.
  for (const Eigen::Vector3d& q : points) {
    EXPECT_LE(std::abs(q.z() - printed.height_at(q.x(), q.y())), std::abs(q.z() - surface.height_at(q.x(), q.y())));
  }
  // Continuous: neighbouring samples 0.05 mm apart never jump by more than the slope allows.
  double worst = 0;
  for (double y = -10; y <= 10; y += 0.05) {
    for (double x = -7.5; x + 0.05 <= 7.5; x += 0.05) {
      worst = std::max(worst, std::abs(printed.height_at(x + 0.05, y) - printed.height_at(x, y)));
    }
  }
  EXPECT_LT(worst, 0.06);
}

TEST(PrintedPad, TheRimFallOffKeepsTheRimsHeightNearTheSupport) {
  const BezierPatch surface = bowl();
  const auto points = disc_points(0.0, 0.0, 4.5, 0.5, &surface);
  const PadSupport support = compute_pad_support({points}, test_pad);
  const PrintedPad rim = make_printed_pad(surface, support, PrintedPadOptions{6.0, PadFalloff::rim});
  const PrintedPad old = make_printed_pad(surface, support, PrintedPadOptions{2.0, PadFalloff::surface});
  const int nx = support.count_x(), ny = support.count_y();
  ASSERT_EQ(rim.rim_mm.size(), support.mask().size());
  EXPECT_TRUE(old.rim_mm.empty());
  // R: the supported printed heights on the support; elsewhere each node the mean of its in-grid
  // neighbours (harmonic) and, by the maximum principle, within the supported heights' range.
  double rim_low = std::numeric_limits<double>::infinity(), rim_high = -rim_low;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (!support.supported(i, j)) continue;
      const double r = rim.rim_mm[static_cast<std::size_t>(j * nx + i)];
      EXPECT_DOUBLE_EQ(
          r, std::clamp(surface.height_at(support.node_x(i), support.node_y(j)), support.low_mm(), support.high_mm()));
      rim_high = std::max(rim_high, r);
    }
  }
  double worst_mean = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double r = rim.rim_mm[static_cast<std::size_t>(j * nx + i)];
      EXPECT_GE(r, rim.floor_mm - 1e-9);
      EXPECT_LE(r, rim_high + 1e-9);
      if (support.supported(i, j)) continue;
      rim_low = std::min(rim_low, r);
      double sum = 0;
      int count = 0;
      for (const auto& [di, dj] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        if (i + di < 0 || j + dj < 0 || i + di >= nx || j + dj >= ny) continue;
        sum += rim.rim_mm[static_cast<std::size_t>((j + dj) * nx + i + di)];
        ++count;
      }
      worst_mean = std::max(worst_mean, std::abs(sum / count - r));
    }
  }
  EXPECT_LT(worst_mean, 1e-5);
  // The bowl's supported rim (radius ≈ 5 mm) is clamped to H ≈ 0.215 mm, 1.215 mm above its
  // floor; 2–2.1 mm past the support the rim rule keeps at least w(2.1 / 6) = 72 % of that height,
  // the old rule nothing.
  EXPECT_GT(rim_low - rim.floor_mm, 1.2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-7.5, 7.5), uy(-10, 10);
  int far = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = ux(rng), y = uy(rng);
    const double d = support.distance_mm(x, y);
    const double p = rim.height_at(x, y);
    EXPECT_GE(p, rim.floor_mm - 1e-12);
    EXPECT_LE(p, rim_high + 1e-12);
    if (support.contains(x, y)) {
      EXPECT_EQ(p, old.height_at(x, y));  // both follow clamp(S, L, H) on the support
    } else if (d >= 6.0) {
      EXPECT_DOUBLE_EQ(p, rim.floor_mm);
    } else if (d >= 2.0 && d <= 2.1) {
      ++far;
      EXPECT_GE(p, rim.floor_mm + 0.71 * (rim_low - rim.floor_mm)) << x << ", " << y;
      EXPECT_DOUBLE_EQ(old.height_at(x, y), old.floor_mm);
    }
  }
  EXPECT_GT(far, 20);
  // Continuous across the support's boundary and the ramp: samples 0.05 mm apart never jump by
  // more than the surface's slope allows.
  double worst = 0;
  for (double y = -10; y <= 10; y += 0.05) {
    for (double x = -7.5; x + 0.05 <= 7.5; x += 0.05) {
      worst = std::max(worst, std::abs(rim.height_at(x + 0.05, y) - rim.height_at(x, y)));
    }
  }
  EXPECT_LT(worst, 0.06);
  // No flat plateau: the ramp falls everywhere it stands above the floor.
  const PrintedPadFigures f = printed_pad_figures(rim.height_function(), surface, support, 0.2);
  EXPECT_LT(f.plateau_fraction, 0.01);
  // Nearly flat only in the ring where the ramp starts (w' = 0 at the rim: slope < 5 % for the first
  // ≈ 0.26 mm of a 1.2 mm fall over 6 mm) along a rim that the clamp holds at H.
  EXPECT_LT(f.near_flat_unsupported_fraction, 0.04);
  EXPECT_GT(f.raised_unsupported_fraction, 0.3);
  EXPECT_LE(f.printed_high_mm, support.high_mm() + 1e-12);
}

TEST(PrintedPad, TheSurfaceFallOffIsTheFormerRule) {
  const BezierPatch surface = bowl();
  const PadSupport support = compute_pad_support({disc_points(2.0, 1.0, 3.0, 0.5, &surface)}, test_pad);
  const PrintedPad old = make_printed_pad(surface, support, PrintedPadOptions{2.0, PadFalloff::surface});
  for (double y = -10; y <= 10; y += 0.7) {
    for (double x = -7.5; x <= 7.5; x += 0.7) {
      const double s = std::clamp(surface.height_at(x, y), support.low_mm(), support.high_mm());
      const double t = std::min(support.distance_mm(x, y) / 2.0, 1.0);
      EXPECT_NEAR(old.height_at(x, y), old.floor_mm + (1 - 3 * t * t + 2 * t * t * t) * (s - old.floor_mm), 1e-12);
    }
  }
}

TEST(PrintedPadFigures, TheSlabClampLeavesAPlateauTheRuleDoesNot) {
  const BezierPatch surface = bowl();  // reaches 0.06·(7.5² + 10²) − 1 = 8.4 mm at the corners
  // The members measured the bowl up to 5 mm (the slab) around the centre.
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& q : disc_points(0.0, 0.0, 9.5, 0.5, &surface)) {
    if (q.z() <= 5.0) points.push_back(q);
  }
  const PadSupport support = compute_pad_support({points}, test_pad);
  const auto clamp = [&](double x, double y) { return std::clamp(surface.height_at(x, y), -5.0, 5.0); };
  const PrintedPadFigures before = printed_pad_figures(clamp, surface, support, 0.2);
  EXPECT_GT(before.plateau_fraction, 0.05);  // the corners above 5 mm: 10 % of the pad
  EXPECT_DOUBLE_EQ(before.printed_high_mm, 5.0);
  const PrintedPad printed = make_printed_pad(surface, support);
  const PrintedPadFigures after = printed_pad_figures(printed.height_function(), surface, support, 0.2);
  EXPECT_LT(after.plateau_fraction, 0.01);
  const PrintedPad old = make_printed_pad(surface, support, PrintedPadOptions{2.0, PadFalloff::surface});
  const PrintedPadFigures former = printed_pad_figures(old.height_function(), surface, support, 0.2);
  EXPECT_LT(former.plateau_fraction, 0.01);
  EXPECT_GT(former.recess_fraction, 0.0);  // the corners beyond its 2 mm fall-off
  EXPECT_LT(after.clamped_on_support_fraction, 0.05);
  EXPECT_LE(after.printed_high_mm, support.high_mm() + 1e-12);
  EXPECT_GE(after.printed_low_mm, printed.floor_mm - 1e-12);
  EXPECT_NEAR(support.low_mm(), -1.0, 1e-9);
}

TEST(PrintedPad, NeverDipsBelowTheDeepestSupportedPoint) {
  // Members measured down to z = −3 mm, but the fit over their support goes no lower than −1 mm
  // (its bottom): the unsupported pad falls off to −1 mm, not to −3 mm, so it adds no dip.
  const BezierPatch surface = bowl();
  std::vector<Eigen::Vector3d> points = disc_points(0.0, 0.0, 2.0, 0.5, &surface);
  points.emplace_back(0.5, 0.5, -3.0);
  const PadSupport support = compute_pad_support({points}, test_pad);
  ASSERT_DOUBLE_EQ(support.low_mm(), -3.0);
  const PrintedPad printed = make_printed_pad(surface, support);
  EXPECT_NEAR(printed.floor_mm, -1.0, 1e-9);
  const PrintedPadFigures f = printed_pad_figures(printed.height_function(), surface, support, 0.2);
  EXPECT_GE(f.printed_low_mm, -1.0 - 1e-9);
  EXPECT_GT(f.recess_fraction, 0.3);     // beyond the 6 mm fall-off of the 2.6 mm support disc
  EXPECT_LT(f.plateau_fraction, 0.005);  // only where the dilated rim rises past the measured range
}

}  // namespace
}  // namespace tipforge
