#include "tipforge/fit/residual.hpp"

#include "expect_error.hpp"
#include "fit_test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tipforge {
namespace {

using fit_testing::test_pad;

TEST(Residuals, StatisticsOfKnownOffsets) {
  const BezierPatch surface = BezierPatch::from_heights(test_pad, fit_testing::cradle_heights());
  const AreaPoints area = {surface.position(0.2, 0.3) + Eigen::Vector3d(0, 0, 0.3),
                           surface.position(0.7, 0.1) + Eigen::Vector3d(0, 0, -0.4), surface.position(0.5, 0.9)};
  const ResidualStats stats = surface_residuals(surface, area);
  ASSERT_EQ(stats.residuals_mm.size(), 3u);
  EXPECT_NEAR(stats.residuals_mm[0], 0.3, 1e-12);
  EXPECT_NEAR(stats.residuals_mm[1], -0.4, 1e-12);
  EXPECT_NEAR(stats.residuals_mm[2], 0.0, 1e-12);
  EXPECT_NEAR(stats.rms_mm, std::sqrt((0.09 + 0.16) / 3), 1e-12);
  EXPECT_NEAR(stats.mean_abs_mm, 0.7 / 3, 1e-12);
  EXPECT_NEAR(stats.max_abs_mm, 0.4, 1e-12);
}

TEST(Residuals, PaperModeSurfaceUsesTheInverseParameterisation) {
  const BezierPatch surface = fit_testing::warped_cradle();
  const AreaPoints area = fit_testing::sample_patch(surface, 300, 4);
  const ResidualStats stats = surface_residuals(surface, area);
  EXPECT_LE(stats.max_abs_mm, 1e-9);
}

TEST(Residuals, FlatTipResidualIsTheHeight) {
  const AreaPoints area = {{0, 0, 1.0}, {1, 2, -0.5}};
  const ResidualStats stats = flat_residuals(area);
  EXPECT_DOUBLE_EQ(stats.residuals_mm[0], 1.0);
  EXPECT_DOUBLE_EQ(stats.residuals_mm[1], -0.5);
  EXPECT_NEAR(stats.max_abs_mm, 1.0, 1e-15);
  EXPECT_NEAR(stats.mean_abs_mm, 0.75, 1e-15);
}

TEST(Residuals, BadAreasAreRejected) {
  EXPECT_THROW_NAMING((void)flat_residuals({}), InvalidInput, "empty contact area");
  EXPECT_THROW_NAMING((void)surface_residuals(BezierPatch(test_pad), {{0, 0, std::nan("")}}), InvalidInput, "point 0",
                      "non-finite");
}

}  // namespace
}  // namespace tipforge
