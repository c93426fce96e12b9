#include "tipforge/fit/bezier_patch.hpp"

#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tipforge {
namespace {

const PadSize test_pad{15.0, 20.0};

Eigen::Matrix4d cradle_heights() {
  Eigen::Matrix4d z;
  z << 1.0, 0.4, 0.3, 0.9,   //
      0.5, -0.2, -0.3, 0.4,  //
      0.6, -0.1, -0.4, 0.5,  //
      1.1, 0.5, 0.2, 0.8;
  return z;
}

/// A patch with perturbed interior x, y (monotone rows, straight edges).
BezierPatch warped_patch() {
  BezierPatch::ControlPoints control = BezierPatch::from_heights(test_pad, cradle_heights()).control_points();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.8, 0.8);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i != 0 && i != 3) control[i * 4 + j].x() += jitter(rng);
      if (j != 0 && j != 3) control[i * 4 + j].y() += jitter(rng);
    }
  }
  return BezierPatch(test_pad, control);
}

/// Direct evaluation of eq. 6 with binomial coefficients.
Eigen::Vector3d reference_position(const BezierPatch& patch, double u, double v) {
  const auto bernstein = [](int i, double t) {
    const double c[4] = {1, 3, 3, 1};
    return c[i] * std::pow(t, i) * std::pow(1 - t, 3 - i);
  };
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p += bernstein(i, u) * bernstein(j, v) * patch.control_point(i, j);
  return p;
}

TEST(BezierPatch, FlatPatchIsZeroOnUniformGrid) {
  const BezierPatch flat(test_pad);
  EXPECT_TRUE(flat.has_uniform_xy());
  EXPECT_DOUBLE_EQ(flat.control_point(0, 0).x(), -7.5);
  EXPECT_DOUBLE_EQ(flat.control_point(3, 3).y(), 10.0);
  EXPECT_NEAR(flat.control_point(1, 2).x(), -2.5, 1e-12);
  EXPECT_NEAR(flat.control_point(1, 2).y(), 10.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(flat.height_at(1.0, -2.0), 0.0);
}

TEST(BezierPatch, EvaluationMatchesEquationSix) {
  const BezierPatch patch = warped_patch();
  for (double u : {0.0, 0.13, 0.5, 0.91, 1.0}) {
    for (double v : {0.0, 0.37, 0.72, 1.0}) {
      EXPECT_LE((patch.position(u, v) - reference_position(patch, u, v)).norm(), 1e-12);
      EXPECT_LE((patch.evaluate(u, v).position - reference_position(patch, u, v)).norm(), 1e-12);
    }
  }
  // Corners interpolate the corner control points.
  EXPECT_LE((patch.position(0, 0) - patch.control_point(0, 0)).norm(), 1e-12);
  EXPECT_LE((patch.position(1, 1) - patch.control_point(3, 3)).norm(), 1e-12);
}

TEST(BezierPatch, DerivativesMatchFiniteDifferences) {
  const BezierPatch patch = warped_patch();
  const double h = 1e-6;
  for (double u : {0.1, 0.45, 0.8}) {
    for (double v : {0.2, 0.6, 0.95}) {
      const PatchPoint p = patch.evaluate(u, v);
      const Eigen::Vector3d du = (patch.position(u + h, v) - patch.position(u - h, v)) / (2 * h);
      const Eigen::Vector3d dv = (patch.position(u, v + h) - patch.position(u, v - h)) / (2 * h);
      EXPECT_LE((p.du - du).norm(), 1e-6 * p.du.norm());
      EXPECT_LE((p.dv - dv).norm(), 1e-6 * p.dv.norm());
    }
  }
}

TEST(BezierPatch, HeightFieldHasXLinearInU) {
  const BezierPatch patch = BezierPatch::from_heights(test_pad, cradle_heights());
  EXPECT_TRUE(patch.has_uniform_xy());
  for (double u : {0.0, 0.3, 0.77, 1.0}) {
    for (double v : {0.0, 0.5, 0.9}) {
      const Eigen::Vector3d p = patch.position(u, v);
      EXPECT_NEAR(p.x(), -7.5 + 15 * u, 1e-12);
      EXPECT_NEAR(p.y(), -10 + 20 * v, 1e-12);
      EXPECT_NEAR(patch.height_at(p.x(), p.y()), p.z(), 1e-12);
    }
  }
  EXPECT_EQ(patch.heights(), cradle_heights());
}

TEST(BezierPatch, PaperModeHeightInvertsTheParameterisation) {
  const BezierPatch patch = warped_patch();
  EXPECT_FALSE(patch.has_uniform_xy());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double u = unit(rng);
    const double v = unit(rng);
    const Eigen::Vector3d p = patch.position(u, v);
    const Eigen::Vector2d uv = patch.parameters_at(p.x(), p.y());
    EXPECT_NEAR(uv.x(), u, 1e-9);
    EXPECT_NEAR(uv.y(), v, 1e-9);
    EXPECT_NEAR(patch.height_at(p.x(), p.y()), p.z(), 1e-10);
  }
  // The pad corners are the patch corners.
  EXPECT_NEAR(patch.height_at(-7.5, -10), patch.control_point(0, 0).z(), 1e-10);
  EXPECT_NEAR(patch.height_at(7.5, 10), patch.control_point(3, 3).z(), 1e-10);
}

TEST(BezierPatch, OutsideTheImageHeightsAreClamped) {
  const BezierPatch patch = warped_patch();
  const Eigen::Vector2d uv = patch.parameters_at(20, 0);
  EXPECT_DOUBLE_EQ(uv.x(), 1.0);
  EXPECT_TRUE(std::isfinite(patch.height_at(-30, 40)));
  const BezierPatch field = BezierPatch::from_heights(test_pad, cradle_heights());
  EXPECT_NEAR(field.height_at(9, 0), field.height_at(7.5, 0), 1e-12);
}

TEST(BezierPatch, JacobianBernsteinCoefficientsReproduceTheDeterminant) {
  const BezierPatch patch = warped_patch();
  const std::array<double, 36> d = patch.jacobian_bernstein_coefficients();
  const auto b5 = [](int i, double t) {
    const double c[6] = {1, 5, 10, 10, 5, 1};
    return c[i] * std::pow(t, i) * std::pow(1 - t, 5 - i);
  };
  for (double u : {0.0, 0.2, 0.55, 1.0}) {
    for (double v : {0.05, 0.4, 0.8}) {
      double det = 0;
      for (int p = 0; p < 6; ++p)
        for (int q = 0; q < 6; ++q) det += d[p * 6 + q] * b5(p, u) * b5(q, v);
      EXPECT_NEAR(det, patch.xy_jacobian(u, v), 1e-9 * 300);
    }
  }
  // On the uniform grid every coefficient is w·l.
  const std::array<double, 36> uniform = BezierPatch(test_pad).jacobian_bernstein_coefficients();
  for (double c : uniform) EXPECT_NEAR(c, 300.0, 1e-9);
}

TEST(BezierPatch, DiscretisationSpacingAndCount) {
  const BezierPatch patch = BezierPatch::from_heights(test_pad, cradle_heights());
  const SurfaceSamples tau = discretise_surface(patch, 0.25);
  EXPECT_EQ(tau.count_u, 61);
  EXPECT_EQ(tau.count_v, 81);
  ASSERT_EQ(tau.points.size(), tau.parameters.size());
  ASSERT_EQ(tau.points.size(), static_cast<std::size_t>(tau.count_u * tau.count_v));
  EXPECT_LE((tau.points[1] - tau.points[0]).head<2>().norm(), 0.25 + 1e-12);
  for (std::size_t k = 0; k < tau.points.size(); k += 97) {
    EXPECT_LE((tau.points[k] - patch.position(tau.parameters[k].x(), tau.parameters[k].y())).norm(), 1e-12);
  }
  const SurfaceSamples coarse = discretise_surface(patch, 0.4);  // 15 / 0.4 is not whole: spacing below 0.4
  EXPECT_LE(15.0 / (coarse.count_u - 1), 0.4);
}

TEST(BezierPatch, BadInputIsRejected) {
  EXPECT_THROW(BezierPatch(PadSize{0.0, 20.0}), InvalidInput);
  EXPECT_THROW(BezierPatch(PadSize{15.0, std::nan("")}), InvalidInput);
  BezierPatch::ControlPoints control = BezierPatch(test_pad).control_points();
  control[5].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(BezierPatch(test_pad, control), InvalidInput);
  EXPECT_THROW((void)discretise_surface(BezierPatch(test_pad), 0.0), InvalidInput);
  EXPECT_THROW((void)discretise_surface(BezierPatch(test_pad), 1e-4), InvalidInput);
}

}  // namespace
}  // namespace tipforge
