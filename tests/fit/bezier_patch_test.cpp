#include "tipforge/fit/bezier_patch.hpp"

#include "expect_error.hpp"
#include "fit_test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <functional>
#include <random>

namespace tipforge {
namespace {

using fit_testing::cradle_heights;
using fit_testing::test_pad;
using fit_testing::warped_cradle;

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
  const BezierPatch patch = warped_cradle();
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
  const BezierPatch patch = warped_cradle();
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
  const BezierPatch patch = warped_cradle();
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
  const BezierPatch patch = warped_cradle();
  const Eigen::Vector2d uv = patch.parameters_at(20, 0);
  EXPECT_DOUBLE_EQ(uv.x(), 1.0);
  EXPECT_TRUE(std::isfinite(patch.height_at(-30, 40)));
  const BezierPatch field = BezierPatch::from_heights(test_pad, cradle_heights());
  EXPECT_NEAR(field.height_at(9, 0), field.height_at(7.5, 0), 1e-12);
}

TEST(BezierPatch, JacobianBernsteinCoefficientsReproduceTheDeterminant) {
  const BezierPatch patch = warped_cradle();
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

// --- thin-plate bending energy -------------------------------------------------------------------

/// The height-field patch equal to f(x, y) when f is a polynomial of degree ≤ 3 in x and in y:
/// interpolation at the 4 × 4 grid u, v ∈ {0, 1/3, 2/3, 1} (exact for such polynomials).
BezierPatch interpolating_patch(const std::function<double(double, double)>& f) {
  const double w = test_pad.width_mm;
  const double l = test_pad.length_mm;
  Eigen::Matrix<double, 16, 16> basis;
  Eigen::Matrix<double, 16, 1> values;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const double u = a / 3.0;
      const double v = b / 3.0;
      const CubicBernstein bu(u);
      const CubicBernstein bv(v);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) basis(a * 4 + b, i * 4 + j) = bu.value[i] * bv.value[j];
      values[a * 4 + b] = f(-w / 2 + u * w, -l / 2 + v * l);
    }
  }
  const Eigen::Matrix<double, 16, 1> z = basis.fullPivLu().solve(values);
  Eigen::Matrix4d heights;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) heights(i, j) = z[i * 4 + j];
  return BezierPatch::from_heights(test_pad, heights);
}

TEST(ThinPlateEnergy, ExactForPolynomialSurfaces) {
  const double w = test_pad.width_mm;
  const double l = test_pad.length_mm;
  const double area = w * l;
  // ∫ x² dx over [-w/2, w/2] = w³/12, ∫ x⁴ dx = w⁵/80.
  const auto m2 = [](double e) { return e * e * e / 12; };
  const auto m4 = [](double e) { return e * e * e * e * e / 80; };
  // Planes bend nothing.
  EXPECT_NEAR(thin_plate_energy(interpolating_patch([](double x, double y) { return 1.0 + 0.3 * x - 0.2 * y; })), 0.0,
              1e-12);
  // S = a x² + b xy + c y²: S_xx = 2a, S_xy = b, S_yy = 2c.
  const double a = 0.03;
  const double b = -0.02;
  const double c = 0.015;
  const BezierPatch quadric =
      interpolating_patch([&](double x, double y) { return a * x * x + b * x * y + c * y * y; });
  const double quadric_energy = area * (4 * a * a + 2 * b * b + 4 * c * c);
  EXPECT_NEAR(thin_plate_energy(quadric), quadric_energy, 1e-12 * quadric_energy);
  // S = x³ / 100: S_xx = 6x / 100.
  const BezierPatch cubic = interpolating_patch([](double x, double /*y*/) { return x * x * x / 100; });
  const double cubic_energy = 36e-4 * m2(w) * l;
  EXPECT_NEAR(thin_plate_energy(cubic), cubic_energy, 1e-11 * cubic_energy);
  // S = x² y² / 1000: S_xx = 2y², S_yy = 2x², S_xy = 4xy (all / 1000).
  const BezierPatch biquadratic = interpolating_patch([](double x, double y) { return x * x * y * y / 1000; });
  const double biquadratic_energy = 1e-6 * (4 * w * m4(l) + 32 * m2(w) * m2(l) + 4 * m4(w) * l);
  EXPECT_NEAR(thin_plate_energy(biquadratic), biquadratic_energy, 1e-11 * biquadratic_energy);
}

TEST(ThinPlateEnergy, MatchesNumericalIntegrationOfAnyPatch) {
  // Random heights: midpoint rule over a 300 × 400 grid with second derivatives by central
  // differences of height_at, independent of the Bernstein second derivatives of the matrix.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> height(-3.0, 3.0);
  Eigen::Matrix4d z;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) z(i, j) = height(rng);
  const BezierPatch patch = BezierPatch::from_heights(test_pad, z);
  const double w = test_pad.width_mm;
  const double l = test_pad.length_mm;
  const int nx = 300;
  const int ny = 400;
  const double dx = w / nx;
  const double dy = l / ny;
  const double h = 1e-3;
  double sum = 0;
  for (int a = 0; a < nx; ++a) {
    for (int b = 0; b < ny; ++b) {
      const double x = -w / 2 + (a + 0.5) * dx;
      const double y = -l / 2 + (b + 0.5) * dy;
      const double s = patch.height_at(x, y);
      const double sxx = (patch.height_at(x + h, y) - 2 * s + patch.height_at(x - h, y)) / (h * h);
      const double syy = (patch.height_at(x, y + h) - 2 * s + patch.height_at(x, y - h)) / (h * h);
      const double sxy = (patch.height_at(x + h, y + h) - patch.height_at(x + h, y - h) -
                          patch.height_at(x - h, y + h) + patch.height_at(x - h, y - h)) /
                         (4 * h * h);
      sum += (sxx * sxx + 2 * sxy * sxy + syy * syy) * dx * dy;
    }
  }
  EXPECT_NEAR(thin_plate_energy(patch), sum, 1e-4 * sum);
}

TEST(ThinPlateEnergy, MatrixIsSymmetricSemidefiniteWithThePlanesAsNullSpace) {
  const Eigen::Matrix<double, 16, 16> k = thin_plate_energy_matrix(test_pad);
  EXPECT_LE((k - k.transpose()).norm(), 1e-15 * k.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 16, 16>> eigen(k);
  const auto& values = eigen.eigenvalues();  // ascending
  for (int e = 0; e < 3; ++e) EXPECT_LE(std::abs(values[e]), 1e-12 * values[15]);
  EXPECT_GT(values[3], 1e-6 * values[15]);
  // The heights of a plane are in the null space.
  Eigen::Matrix<double, 16, 1> plane;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d xy = BezierPatch::grid_xy(test_pad, i, j);
      plane[i * 4 + j] = 2.0 - 0.4 * xy.x() + 0.7 * xy.y();
    }
  }
  EXPECT_LE((k * plane).norm(), 1e-13 * k.norm() * plane.norm());
  EXPECT_THROW_NAMING((void)thin_plate_energy_matrix(PadSize{-1.0, 20.0}), InvalidInput, "width_mm = -1");
}

TEST(BezierPatch, BadInputIsRejected) {
  EXPECT_THROW_NAMING(BezierPatch(PadSize{0.0, 20.0}), InvalidInput, "width_mm = 0");
  EXPECT_THROW_NAMING(BezierPatch(PadSize{15.0, std::nan("")}), InvalidInput, "length_mm = nan");
  BezierPatch::ControlPoints control = BezierPatch(test_pad).control_points();
  control[5].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW_NAMING(BezierPatch(test_pad, control), InvalidInput, "rho_11");
  EXPECT_THROW_NAMING((void)discretise_surface(BezierPatch(test_pad), 0.0), InvalidInput, "resolution_mm = 0");
  EXPECT_THROW_NAMING((void)discretise_surface(BezierPatch(test_pad), 1e-4), InvalidInput, "resolution_mm = 0.0001");
}

}  // namespace
}  // namespace tipforge
