// The geometry helpers of a pad that sinks into the body (src/solid/sunken_pad.cpp), against
// closed forms on simple polygons and on the Baxter slot.
#include "solid_internal.hpp"
#include "solid_test_support.hpp"
#include "tipforge/core/mesh_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tipforge {
namespace {

using solid_detail::distance_to_polygon;
using solid_detail::integrate_polyline;
using solid_detail::offset_top_over;
using solid_detail::polygon_top_over;

// A T-shaped profile like a slot's: a stem 2 wide up to y = 3, a bar 6 wide from y = 3 to 4, a
// ridge 2 wide up to y = 5 (counter-clockwise).
const std::vector<Eigen::Vector2d>& tee() {
  static const std::vector<Eigen::Vector2d> p = {{-1, 0}, {1, 0},  {1, 3},  {3, 3},  {3, 4},  {1, 4},
                                                 {1, 5},  {-1, 5}, {-1, 4}, {-3, 4}, {-3, 3}, {-1, 3}};
  return p;
}

TEST(SunkenPad, PolygonTopOverAnInterval) {
  EXPECT_DOUBLE_EQ(polygon_top_over(tee(), -0.5, 0.5), 5.0);  // over the ridge
  EXPECT_DOUBLE_EQ(polygon_top_over(tee(), 1.5, 2.5), 4.0);   // over the bar
  EXPECT_DOUBLE_EQ(polygon_top_over(tee(), 0.9, 2.5), 5.0);   // reaches the ridge's side
  EXPECT_DOUBLE_EQ(polygon_top_over(tee(), 3.0, 9.0), 4.0);   // touches the bar's end
  EXPECT_EQ(polygon_top_over(tee(), 3.1, 9.0), -std::numeric_limits<double>::infinity());
  // A slanted edge: the triangle (0, 0), (4, 0), (0, 4) over x ∈ [1, 2] is highest at x = 1.
  EXPECT_NEAR(polygon_top_over({{0, 0}, {4, 0}, {0, 4}}, 1, 2), 3.0, 1e-12);
}

TEST(SunkenPad, OffsetTopIsTheDiscOffsetsUpperEnvelope) {
  const double r = 1.5;
  // Over the ridge the offset stands r above it.
  EXPECT_NEAR(offset_top_over(tee(), 0, 0, r), 5 + r, 1e-9);
  // Beside the ridge, at x = 1 + a (a < r): the ridge's corner (1, 5) gives 5 + √(r² − a²), the bar
  // 4 + r; the larger wins.
  for (const double a : {0.3, 0.9, 1.2, 1.4}) {
    EXPECT_NEAR(offset_top_over(tee(), 1 + a, 1 + a, r), std::max(5 + std::sqrt(r * r - a * a), 4 + r), 1e-9) << a;
  }
  // Beyond the bar's end by b < r: its corner (3, 4).
  EXPECT_NEAR(offset_top_over(tee(), 3.8, 3.8, r), 4 + std::sqrt(r * r - 0.64), 1e-9);
  // Out of reach.
  EXPECT_EQ(offset_top_over(tee(), 4.6, 6, r), -std::numeric_limits<double>::infinity());
  // An interval takes the largest value over it (here its end nearest the ridge).
  EXPECT_NEAR(offset_top_over(tee(), 2.0, 2.6, r), offset_top_over(tee(), 2.0, 2.0, r), 1e-9);
  // A 45° edge, y = x with the triangle below it: over x = 2 the disc around (2 + r/√2, 2 + r/√2)
  // reaches highest, r·√2 above the line.
  const std::vector<Eigen::Vector2d> wedge = {{0, 0}, {4, 0}, {4, 4}};
  EXPECT_NEAR(offset_top_over(wedge, 2, 2, r), 2 + r * std::sqrt(2.0), 1e-9);
}

TEST(SunkenPad, DistanceToPolygonAndPolylineIntegral) {
  EXPECT_NEAR(distance_to_polygon(tee(), {0, 6.5}), 1.5, 1e-12);
  EXPECT_NEAR(distance_to_polygon(tee(), {2, 2}), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_polygon(tee(), {4, 5}), std::sqrt(2.0), 1e-12);
  // ∫ of the hat through (0, 0), (1, 2), (3, 0): 3 in all; over [0.5, 2] two trapezoids.
  const std::vector<double> xs = {0, 1, 3}, ys = {0, 2, 0};
  EXPECT_NEAR(integrate_polyline(xs, ys, -5, 5), 3.0, 1e-12);
  EXPECT_NEAR(integrate_polyline(xs, ys, 0.5, 2), 0.5 * (1 + 2) * 0.5 + 0.5 * (2 + 1) * 1, 1e-12);
  EXPECT_DOUBLE_EQ(integrate_polyline(xs, ys, 4, 5), 0.0);
}

TEST(SunkenPad, CutPrismIsClosedAndHasTheProfilesVolume) {
  const TriangleMesh cut = solid_detail::pad_cut_prism({0, 1, 2, 3}, {1, 1, 0.5, 0.5}, 2, -1, 3);
  EXPECT_NEAR(signed_volume(cut), 4 * (1 + 0.5 * (1 + 1.5) + 1.5), 1e-9);
  const MeshReport report = report_mesh(cut);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_EQ(report.components, 1u);
}

}  // namespace
}  // namespace tipforge
