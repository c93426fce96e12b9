#include "tipforge/fit/surface_fit.hpp"

#include "expect_error.hpp"
#include "fit_internal.hpp"
#include "fit_test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace tipforge {
namespace {

using fit_testing::test_pad;
using ::testing::HasSubstr;

FitOptions options_for(SurfaceParameterisation parameterisation,
                       double smoothness_weight = FitOptions{}.smoothness_weight) {
  FitOptions options;
  options.parameterisation = parameterisation;
  options.smoothness_weight = smoothness_weight;
  return options;
}

double overall_rms(const FitResult& result) {
  double sum = 0;
  std::size_t count = 0;
  for (const ResidualStats& stats : result.residuals) {
    for (double r : stats.residuals_mm) sum += r * r;
    count += stats.residuals_mm.size();
  }
  return std::sqrt(sum / static_cast<double>(count));
}

/// Paper-mode structural checks: eq. 8, monotone rows, a positive xy Jacobian over a grid and
/// height_at consistent with the parameterisation.
void expect_paper_height_field(const FitResult& result, const FitOptions& options) {
  const BezierPatch& s = result.surface;
  const double w = test_pad.width_mm;
  const double l = test_pad.length_mm;
  EXPECT_NEAR(s.control_point(0, 0).x(), -w / 2, 1e-9);
  EXPECT_NEAR(s.control_point(0, 3).x(), -w / 2, 1e-9);
  EXPECT_NEAR(s.control_point(3, 0).x(), w / 2, 1e-9);
  EXPECT_NEAR(s.control_point(3, 3).x(), w / 2, 1e-9);
  EXPECT_NEAR(s.control_point(0, 0).y(), -l / 2, 1e-9);
  EXPECT_NEAR(s.control_point(3, 0).y(), -l / 2, 1e-9);
  EXPECT_NEAR(s.control_point(0, 3).y(), l / 2, 1e-9);
  EXPECT_NEAR(s.control_point(3, 3).y(), l / 2, 1e-9);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i < 3) {
        EXPECT_GE(s.control_point(i + 1, j).x() - s.control_point(i, j).x(), options.monotone_margin_mm - 1e-9);
      }
      if (j < 3) {
        EXPECT_GE(s.control_point(i, j + 1).y() - s.control_point(i, j).y(), options.monotone_margin_mm - 1e-9);
      }
    }
  }
  EXPECT_LE(result.max_constraint_violation_mm, 1e-9);
  EXPECT_GT(result.min_jacobian_coefficient_mm2, 0.0);
  for (int a = 0; a <= 40; ++a) {
    for (int b = 0; b <= 40; ++b) {
      const double u = a / 40.0;
      const double v = b / 40.0;
      EXPECT_GT(s.xy_jacobian(u, v), 0.0) << "u = " << u << ", v = " << v;
      if (a % 8 == 3 && b % 8 == 5) {
        const Eigen::Vector3d p = s.position(u, v);
        EXPECT_NEAR(s.height_at(p.x(), p.y()), p.z(), 1e-9);
      }
    }
  }
}

// --- γ and the cardinality rule --------------------------------------------------------------

TEST(SurfaceDifference, MeanOverTheAreaWhenItIsSmaller) {
  const BezierPatch flat(test_pad);
  AreaPoints area;
  for (int k = 0; k < 10; ++k) area.emplace_back(-5.0 + k, 1.0, 1.0);
  EXPECT_NEAR(surface_difference(flat, area, 0.25), 1.0, 1e-12);
}

TEST(SurfaceDifference, TiesUseTheSurfaceSamplesAsTheSmallerSet) {
  // Resolution 5 mm: τ has 4 × 5 = 20 samples at x ∈ {-7.5, -2.5, 2.5, 7.5}, y ∈ {-10, …, 10}.
  const BezierPatch flat(test_pad);
  const SurfaceSamples tau = discretise_surface(flat, 5.0);
  ASSERT_EQ(tau.points.size(), 20u);
  AreaPoints area(tau.points.begin(), tau.points.end() - 1);   // 19 points on samples 0 … 18
  area[0].z() = 1.0;                                           // above sample 0
  area.push_back(tau.points[0] + Eigen::Vector3d(0, 0, 2.0));  // 20 points: a tie
  // Mean over τ: sample 0 → the z = 1 point (1 mm²), sample 19 → a z = 0 neighbour: 1/20.
  EXPECT_NEAR(surface_difference(flat, area, 5.0), 1.0 / 20.0, 1e-12);
  // One point fewer: the area is smaller, mean over its 19 points: (1 + 4) / 19.
  area.erase(area.begin() + 5);
  EXPECT_NEAR(surface_difference(flat, area, 5.0), 5.0 / 19.0, 1e-12);
}

TEST(SurfaceDifference, PrimitiveObjectiveSumsTheMembers) {
  const BezierPatch surface = BezierPatch::from_heights(test_pad, fit_testing::cradle_heights());
  const std::vector<AreaPoints> members = {fit_testing::sample_patch(surface, 300, 1, 0.1),
                                           fit_testing::sample_patch(surface, 200, 2, 0.2)};
  const PrimitiveMatches matches = match_primitive(surface, members, 0.25);
  ASSERT_EQ(matches.member_objectives.size(), 2u);
  EXPECT_NEAR(matches.objective, matches.member_objectives[0] + matches.member_objectives[1], 1e-15);
  EXPECT_NEAR(matches.member_objectives[0], surface_difference(surface, members[0], 0.25), 1e-15);
  EXPECT_NEAR(primitive_objective(surface, members, 0.25), matches.objective, 1e-15);
  EXPECT_EQ(matches.pairs.size(), 500u);
  for (std::size_t k = 1; k < matches.pairs.size(); ++k)
    EXPECT_LE(matches.pairs[k - 1].sample, matches.pairs[k].sample);
}

// --- the inner model and its gradient ---------------------------------------------------------

/// Central differences of f (a function of the surface) in the free coordinates x of `surface`.
template <typename F>
Eigen::VectorXd numeric_gradient(const BezierPatch& surface, SurfaceParameterisation parameterisation, F f) {
  const Eigen::VectorXd x = free_coordinates(surface, parameterisation);
  Eigen::VectorXd numeric(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double h = 1e-5 * std::max(1.0, std::abs(x[k]));
    Eigen::VectorXd plus = x;
    Eigen::VectorXd minus = x;
    plus[k] += h;
    minus[k] -= h;
    numeric[k] = (f(with_free_coordinates(surface, parameterisation, plus)) -
                  f(with_free_coordinates(surface, parameterisation, minus))) /
                 (2 * h);
  }
  return numeric;
}

/// Relative error of the analytic gradient against central differences.
double gradient_error(const BezierPatch& surface, const PrimitiveMatches& matches,
                      SurfaceParameterisation parameterisation) {
  Eigen::VectorXd analytic;
  (void)matched_objective(surface, matches, parameterisation, &analytic);
  const Eigen::VectorXd numeric = numeric_gradient(surface, parameterisation, [&](const BezierPatch& patch) {
    return matched_objective(patch, matches, parameterisation);
  });
  return (analytic - numeric).norm() / analytic.norm();
}

TEST(MatchedObjective, GradientEqualsFiniteDifferences) {
  const BezierPatch truth = fit_testing::warped_cradle();
  // Resolution 1 mm: τ has 16 × 21 = 336 samples, so the 500-point member is the larger set of γ
  // (τ matched into it) and the 150-point member the smaller: both kinds of pairs are checked.
  const std::vector<AreaPoints> members = {fit_testing::sample_patch(truth, 500, 5, 0.1),
                                           fit_testing::sample_patch(truth, 150, 6, 0.1)};
  Eigen::Matrix4d z = fit_testing::cradle_heights() * 0.7;
  z(1, 2) += 0.3;
  const BezierPatch field = BezierPatch::from_heights(test_pad, z);
  const PrimitiveMatches field_matches = match_primitive(field, members, 1.0);
  EXPECT_LE(gradient_error(field, field_matches, SurfaceParameterisation::height_field), 1e-6);
  EXPECT_LE(gradient_error(field, field_matches, SurfaceParameterisation::paper), 1e-6);
  const PrimitiveMatches warped_matches = match_primitive(truth, members, 1.0);
  EXPECT_LE(gradient_error(truth, warped_matches, SurfaceParameterisation::paper), 1e-6);
}

TEST(SmoothnessEnergy, GradientEqualsFiniteDifferences) {
  // E = zᵀKz is quadratic: central differences are exact up to rounding.
  const BezierPatch truth = fit_testing::warped_cradle();
  for (SurfaceParameterisation mode : {SurfaceParameterisation::height_field, SurfaceParameterisation::paper}) {
    SCOPED_TRACE(to_string(mode));
    const BezierPatch surface = mode == SurfaceParameterisation::paper
                                    ? truth
                                    : BezierPatch::from_heights(test_pad, fit_testing::cradle_heights());
    const Eigen::VectorXd x = free_coordinates(surface, mode);
    Eigen::VectorXd analytic;
    const double energy = smoothness_energy(surface, mode, &analytic);
    EXPECT_NEAR(energy, thin_plate_energy(surface), 1e-12 * energy);
    ASSERT_EQ(analytic.size(), x.size());
    Eigen::VectorXd numeric(x.size());
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      Eigen::VectorXd plus = x;
      Eigen::VectorXd minus = x;
      plus[k] += 1e-4;
      minus[k] -= 1e-4;
      numeric[k] = (smoothness_energy(with_free_coordinates(surface, mode, plus), mode) -
                    smoothness_energy(with_free_coordinates(surface, mode, minus), mode)) /
                   2e-4;
    }
    EXPECT_LE((analytic - numeric).norm(), 1e-7 * analytic.norm());
  }
}

TEST(SmoothnessEnergy, RegularisedInnerObjectiveGradientEqualsFiniteDifferences) {
  // The inner solve minimises matched_objective + λ·E (fit_detail::SmoothnessTerm).
  const BezierPatch truth = fit_testing::warped_cradle();
  const std::vector<AreaPoints> members = {fit_testing::sample_patch(truth, 500, 5, 0.1),
                                           fit_testing::sample_patch(truth, 150, 6, 0.1)};
  const double lambda = smoothness_lambda(test_pad, members.size(), 1e-4);
  EXPECT_NEAR(lambda, 1e-4 * 2 * 300.0, 1e-15);
  const fit_detail::SmoothnessTerm term(test_pad, lambda);
  for (SurfaceParameterisation mode : {SurfaceParameterisation::height_field, SurfaceParameterisation::paper}) {
    SCOPED_TRACE(to_string(mode));
    const BezierPatch surface = mode == SurfaceParameterisation::paper
                                    ? truth
                                    : BezierPatch::from_heights(test_pad, fit_testing::cradle_heights() * 0.7);
    const PrimitiveMatches matches = match_primitive(surface, members, 1.0);
    const auto value = [&](const BezierPatch& patch, Eigen::VectorXd* gradient) {
      Eigen::VectorXd g_model;
      Eigen::VectorXd g_smooth;
      const double v = matched_objective(patch, matches, mode, gradient ? &g_model : nullptr) +
                       term.evaluate(patch.control_points(), mode, gradient ? &g_smooth : nullptr);
      if (gradient) *gradient = g_model + g_smooth;
      return v;
    };
    Eigen::VectorXd analytic;
    const double at_x = value(surface, &analytic);
    EXPECT_NEAR(at_x - matched_objective(surface, matches, mode), lambda * thin_plate_energy(surface), 1e-12 * at_x);
    const Eigen::VectorXd numeric =
        numeric_gradient(surface, mode, [&](const BezierPatch& patch) { return value(patch, nullptr); });
    EXPECT_LE((analytic - numeric).norm(), 1e-6 * analytic.norm());
  }
}

TEST(MatchedObjective, EqualsGammaWhenPointsSitOnTheirSamples) {
  const BezierPatch surface = BezierPatch::from_heights(test_pad, fit_testing::cradle_heights());
  const SurfaceSamples tau = discretise_surface(surface, 0.25);
  AreaPoints area;
  for (std::size_t k = 0; k < tau.points.size(); k += 13) area.push_back(tau.points[k] + Eigen::Vector3d(0, 0, 0.01));
  const PrimitiveMatches matches = match_primitive(surface, {area}, 0.25);
  // Every point is matched to the sample right below it: the tangent-plane distance along z of a
  // point 0.01 mm above the surface is 0.01·n_z², slightly below γ's 0.01.
  EXPECT_NEAR(matches.objective, 1e-4, 1e-12);
  const double model = matched_objective(surface, matches, SurfaceParameterisation::height_field);
  EXPECT_LE(model, matches.objective);
  EXPECT_GT(model, 0.5 * matches.objective);
}

TEST(PaperConstraints, JacobiansEqualFiniteDifferences) {
  FitOptions options = options_for(SurfaceParameterisation::paper);
  options.paper_fix_edges = true;
  const fit_detail::PaperConstraints constraints(test_pad, options);
  EXPECT_EQ(constraints.equality_count(), 16u);
  EXPECT_EQ(constraints.inequality_count(), 60u);
  const Eigen::VectorXd x = free_coordinates(fit_testing::warped_cradle(), SurfaceParameterisation::paper);
  const unsigned m = constraints.inequality_count();
  std::vector<double> c(m);
  std::vector<double> g(static_cast<std::size_t>(m) * 48);
  constraints.inequalities(x.data(), c.data(), g.data());
  double max_error = 0;
  double max_gradient = 0;
  for (int k = 0; k < 48; ++k) {
    Eigen::VectorXd plus = x;
    Eigen::VectorXd minus = x;
    plus[k] += 1e-6;
    minus[k] -= 1e-6;
    std::vector<double> cp(m);
    std::vector<double> cm(m);
    constraints.inequalities(plus.data(), cp.data(), nullptr);
    constraints.inequalities(minus.data(), cm.data(), nullptr);
    for (unsigned r = 0; r < m; ++r) {
      max_error = std::max(max_error, std::abs((cp[r] - cm[r]) / 2e-6 - g[r * 48 + k]));
      max_gradient = std::max(max_gradient, std::abs(g[r * 48 + k]));
    }
  }
  EXPECT_LE(max_error, 1e-6 * max_gradient);
  // The Jacobian rows agree with BezierPatch's coefficients.
  const std::array<double, 36> d = fit_testing::warped_cradle().jacobian_bernstein_coefficients();
  const double margin = options.jacobian_margin_fraction * test_pad.width_mm * test_pad.length_mm;
  for (int r = 0; r < 36; ++r) EXPECT_NEAR(c[24 + r], margin - d[r], 1e-9);
}

// --- recovery of known surfaces ---------------------------------------------------------------

std::vector<AreaPoints> sampled_primitive(const BezierPatch& truth, double sigma) {
  return {fit_testing::sample_patch(truth, 2000, 21, sigma), fit_testing::sample_patch(truth, 2000, 22, sigma),
          fit_testing::sample_patch(truth, 2000, 23, sigma)};
}

TEST(FitPrimitiveSurface, RecoversAHeightFieldPatch) {
  const BezierPatch truth = BezierPatch::from_heights(test_pad, fit_testing::cradle_heights());
  for (SurfaceParameterisation mode : {SurfaceParameterisation::height_field, SurfaceParameterisation::paper}) {
    SCOPED_TRACE(to_string(mode));
    // Exact recovery is a property of eq. 10 alone; the default smoothness biases the 1.5 mm relief
    // of the cradle by a few µm (the noisy case below runs with it).
    const FitResult clean = fit_primitive_surface(sampled_primitive(truth, 0.0), test_pad, options_for(mode, 0.0));
    EXPECT_LE(overall_rms(clean), 1e-3);
    const FitResult biased = fit_primitive_surface(sampled_primitive(truth, 0.0), test_pad, options_for(mode));
    EXPECT_LE(overall_rms(biased), 0.01);
    const FitResult noisy = fit_primitive_surface(sampled_primitive(truth, 0.05), test_pad, options_for(mode));
    EXPECT_NEAR(overall_rms(noisy), 0.05, 0.005);
    EXPECT_LE(noisy.total_objective, noisy.total_objective_start);
  }
}

TEST(FitPrimitiveSurface, PaperModeRecoversAWarpedPatch) {
  const BezierPatch truth = fit_testing::warped_cradle();
  const FitOptions options = options_for(SurfaceParameterisation::paper);
  // Exact recovery without smoothness (see RecoversAHeightFieldPatch); the noisy case uses the default.
  const FitOptions exact = options_for(SurfaceParameterisation::paper, 0.0);
  const FitResult clean = fit_primitive_surface(sampled_primitive(truth, 0.0), test_pad, exact);
  EXPECT_LE(overall_rms(clean), 1e-3) << clean.stop_reason << ", NLopt " << clean.nlopt_status;
  expect_paper_height_field(clean, exact);
  // The x-y freedom is used: the uniform-grid height field cannot represent the warped patch as well.
  const FitResult field = fit_primitive_surface(sampled_primitive(truth, 0.0), test_pad,
                                                options_for(SurfaceParameterisation::height_field, 0.0));
  EXPECT_LT(overall_rms(clean), 0.5 * overall_rms(field));
  EXPECT_FALSE(clean.surface.has_uniform_xy());
  const FitResult noisy = fit_primitive_surface(sampled_primitive(truth, 0.05), test_pad, options);
  EXPECT_NEAR(overall_rms(noisy), 0.05, 0.005);
  expect_paper_height_field(noisy, options);
}

TEST(FitPrimitiveSurface, ReportsItsRun) {
  const std::vector<AreaPoints> members = fit_testing::groove_primitive();
  for (SurfaceParameterisation mode : {SurfaceParameterisation::height_field, SurfaceParameterisation::paper}) {
    SCOPED_TRACE(to_string(mode));
    const FitResult result = fit_primitive_surface(members, test_pad, options_for(mode));
    EXPECT_EQ(result.parameterisation, mode);
    EXPECT_GE(result.outer_rounds, 1);
    EXPECT_EQ(result.round_statuses.size(), static_cast<std::size_t>(result.outer_rounds));
    EXPECT_EQ(result.nlopt_status, result.round_statuses.back());
    EXPECT_GE(result.inner_evaluations, result.outer_rounds);
    EXPECT_FALSE(result.stop_reason.empty());
    EXPECT_EQ(result.member_objectives.size(), members.size());
    EXPECT_EQ(result.residuals.size(), members.size());
    EXPECT_NEAR(result.objective, primitive_objective(result.surface, members, 0.25), 1e-12);
    EXPECT_NEAR(result.objective_start,
                primitive_objective(least_squares_height_field(members, test_pad), members, 0.25), 1e-12);
    EXPECT_EQ(result.improved, result.total_objective < result.total_objective_start);
    // F = eq. 10 + λ·E, λ = smoothness_weight · N · w·l, with E the thin-plate energy of the heights.
    const double lambda = options_for(mode).smoothness_weight * static_cast<double>(members.size()) *
                          test_pad.width_mm * test_pad.length_mm;
    EXPECT_NEAR(result.smoothness_lambda_mm2, lambda, 1e-12 * lambda);
    EXPECT_NEAR(result.smoothness_energy, thin_plate_energy(result.surface), 1e-9 * result.smoothness_energy);
    EXPECT_NEAR(result.total_objective, result.objective + lambda * result.smoothness_energy,
                1e-12 * result.total_objective);
    const BezierPatch start = least_squares_height_field(members, test_pad);
    EXPECT_NEAR(result.smoothness_energy_start, thin_plate_energy(start), 1e-9 * result.smoothness_energy_start);
    EXPECT_NEAR(result.total_objective_start, result.objective_start + lambda * result.smoothness_energy_start,
                1e-12 * result.total_objective_start);
  }
}

/// Points of a tilted cylinder z = 0.05·(x + 3)² + 0.1·y covering only x ∈ [-7.5, 0], y ∈ [-4, 6].
AreaPoints partial_area(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-7.5, 0.0);
  std::uniform_real_distribution<double> y(-4.0, 6.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  AreaPoints area;
  for (int k = 0; k < n; ++k) {
    const double px = x(rng);
    const double py = y(rng);
    area.emplace_back(px, py, 0.05 * (px + 3) * (px + 3) + 0.1 * py + noise(rng));
  }
  return area;
}

TEST(FitPrimitiveSurface, NeverEndsWorseThanItsStart) {
  const BezierPatch truth = fit_testing::warped_cradle();
  std::vector<std::vector<AreaPoints>> problems = {
      fit_testing::groove_primitive(600),
      {fit_testing::sample_patch(truth, 400, 31, 0.3), fit_testing::sample_patch(truth, 50, 32, 0.0)},
      // A single member; at resolution 1 mm (336 samples) the 600- and 400-point members are larger than τ.
      {fit_testing::sample_groove(300, 41, 35.0, 2.0, 0.0, 0.1)},
      {partial_area(500, 51), partial_area(80, 52)},
  };
  for (std::size_t k = 0; k < problems.size(); ++k) {
    for (SurfaceParameterisation mode : {SurfaceParameterisation::height_field, SurfaceParameterisation::paper}) {
      for (double resolution : {0.25, 1.0}) {
        // With smoothness on (the default) and off (the paper's eq. 10 alone).
        for (double smoothness : {FitOptions{}.smoothness_weight, 0.0}) {
          SCOPED_TRACE("problem " + std::to_string(k) + ", " + to_string(mode) + ", resolution " +
                       std::to_string(resolution) + ", smoothness " + std::to_string(smoothness));
          FitOptions options = options_for(mode);
          options.resolution_mm = resolution;
          options.smoothness_weight = smoothness;
          options.max_inner_evaluations = 40;  // stop inner solves early too
          const FitResult result = fit_primitive_surface(problems[k], test_pad, options);
          EXPECT_LE(result.total_objective, result.total_objective_start);
          if (mode == SurfaceParameterisation::paper) expect_paper_height_field(result, options);
        }
      }
    }
  }
}

/// A corner-like contact area: a rounded cone z = −3 + 0.8·sqrt((x + 5.5)² + (y + 7.5)² + 36) around a
/// contact near the pad corner (−7.5, −10), with the points above h/2 = 5 mm outside the contact
/// cuboid and absent, so the area is a blob over about 30 % of the pad; `n` points, z noise `sigma`.
AreaPoints corner_blob(int n, std::uint64_t seed, double sigma) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-test_pad.width_mm / 2, test_pad.width_mm / 2);
  std::uniform_real_distribution<double> y(-test_pad.length_mm / 2, test_pad.length_mm / 2);
  std::normal_distribution<double> noise(0.0, sigma);
  AreaPoints area;
  while (area.size() < static_cast<std::size_t>(n)) {
    const double px = x(rng);
    const double py = y(rng);
    const double z = -3.0 + 0.8 * std::sqrt((px + 5.5) * (px + 5.5) + (py + 7.5) * (py + 7.5) + 36.0);
    if (z > 5.0) continue;
    area.emplace_back(px, py, z + noise(rng));
  }
  return area;
}

double max_abs_height(const BezierPatch& surface) {
  return surface.heights().cwiseAbs().maxCoeff();
}

TEST(FitPrimitiveSurface, SmoothnessBoundsTheSurfaceOverUncoveredPad) {
  const double h = 10.0;  // contact cuboid depth of the bundled example
  const std::vector<AreaPoints> members = {corner_blob(200, 61, 0.2), corner_blob(130, 62, 0.2)};
  // The blob covers about 30 % of the pad: count pad cells with a point nearby.
  int covered = 0;
  for (int a = 0; a < 30; ++a) {
    for (int b = 0; b < 40; ++b) {
      const Eigen::Vector2d cell(-7.25 + 0.5 * a, -9.75 + 0.5 * b);
      const double z =
          -3.0 + 0.8 * std::sqrt((cell.x() + 5.5) * (cell.x() + 5.5) + (cell.y() + 7.5) * (cell.y() + 7.5) + 36.0);
      if (z <= 5.0) ++covered;
    }
  }
  EXPECT_NEAR(covered / 1200.0, 0.3, 0.03);

  FitOptions free_options;
  free_options.smoothness_weight = 0;
  const FitResult free_fit = fit_primitive_surface(members, test_pad, free_options);
  const FitResult smooth_fit = fit_primitive_surface(members, test_pad, FitOptions{});
  ASSERT_GT(FitOptions{}.smoothness_weight, 0.0);
  // Without smoothness the heights over the uncovered pad run away; with it they stay within 3 h,
  // close to the cone's own continuation (at most about 14 mm over the pad).
  EXPECT_GT(max_abs_height(free_fit.surface), 3 * h);
  EXPECT_LE(max_abs_height(smooth_fit.surface), 3 * h);
  EXPECT_LE(max_abs_height(smooth_fit.surface), 2 * h);
  EXPECT_LT(smooth_fit.smoothness_energy, 0.5 * free_fit.smoothness_energy);
  // ... at a small price on the covered data: eq. 10 within a few % of the unregularised fit.
  EXPECT_LE(smooth_fit.objective, 1.08 * free_fit.objective);
  EXPECT_EQ(free_fit.smoothness_lambda_mm2, 0.0);
  EXPECT_EQ(free_fit.total_objective, free_fit.objective);
  // Where the data is, the surface still follows the cone.
  for (const ResidualStats& stats : smooth_fit.residuals) EXPECT_LE(stats.rms_mm, 0.3);
  // Paper mode applies the same energy to its z coordinates.
  const FitResult paper_fit = fit_primitive_surface(members, test_pad, options_for(SurfaceParameterisation::paper));
  EXPECT_LE(max_abs_height(paper_fit.surface), 2 * h);
  EXPECT_LE(paper_fit.total_objective, paper_fit.total_objective_start);
}

TEST(FitPrimitiveSurface, GrooveBeatsTheFlatTip) {
  const std::vector<AreaPoints> members = fit_testing::groove_primitive();
  for (SurfaceParameterisation mode : {SurfaceParameterisation::height_field, SurfaceParameterisation::paper}) {
    SCOPED_TRACE(to_string(mode));
    const FitOptions options = options_for(mode);
    const FitResult result = fit_primitive_surface(members, test_pad, options);
    EXPECT_LT(result.objective, 0.1 * result.flat.objective);
    for (std::size_t i = 0; i < members.size(); ++i) {
      EXPECT_LT(result.residuals[i].rms_mm, result.flat.residuals[i].rms_mm);
    }
    // The groove's floor is lower than its sides: a concave cradle along y.
    EXPECT_LT(result.surface.height_at(0, 0), result.surface.height_at(6, 0) - 1.0);
    if (mode == SurfaceParameterisation::paper) expect_paper_height_field(result, options);
  }
}

TEST(FitPrimitiveSurface, PaperModeWithFixedEdgesKeepsTheBoundaryStraight) {
  FitOptions options = options_for(SurfaceParameterisation::paper);
  options.paper_fix_edges = true;
  const FitResult result = fit_primitive_surface(fit_testing::groove_primitive(800), test_pad, options);
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(result.surface.control_point(0, j).x(), -7.5, 1e-9);
    EXPECT_NEAR(result.surface.control_point(3, j).x(), 7.5, 1e-9);
    EXPECT_NEAR(result.surface.control_point(j, 0).y(), -10.0, 1e-9);
    EXPECT_NEAR(result.surface.control_point(j, 3).y(), 10.0, 1e-9);
  }
  expect_paper_height_field(result, options);
  EXPECT_LE(result.total_objective, result.total_objective_start);
}

// --- flat baseline and start --------------------------------------------------------------------

TEST(FlatTip, ObjectiveAndResidualsOfTheFlatSurface) {
  const std::vector<AreaPoints> members = fit_testing::groove_primitive(400);
  const FlatTipEvaluation flat = evaluate_flat_tip(members, test_pad);
  EXPECT_NEAR(flat.objective, primitive_objective(BezierPatch(test_pad), members, 0.25), 1e-15);
  ASSERT_EQ(flat.residuals.size(), members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    ASSERT_EQ(flat.residuals[i].residuals_mm.size(), members[i].size());
    for (std::size_t k = 0; k < members[i].size(); ++k) {
      EXPECT_DOUBLE_EQ(flat.residuals[i].residuals_mm[k], members[i][k].z());
    }
    // The flat samples lie at z = 0, so γ is the mean of p_z² (the area is the smaller set).
    double mean = 0;
    for (const Eigen::Vector3d& p : members[i]) mean += p.z() * p.z();
    EXPECT_NEAR(flat.member_objectives[i], mean / static_cast<double>(members[i].size()), 1e-12);
  }
}

TEST(LeastSquaresStart, HandlesPartialCoverage) {
  // Points only on the left third of the pad: the smoothness term keeps the system regular.
  AreaPoints area;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> x(-7.5, -3.0);
  std::uniform_real_distribution<double> y(-10.0, 10.0);
  for (int k = 0; k < 200; ++k) {
    const double px = x(rng);
    const double py = y(rng);
    area.emplace_back(px, py, 0.2 * px + 0.05 * py + 1.0);
  }
  const BezierPatch start = least_squares_height_field({area}, test_pad);
  EXPECT_TRUE(start.heights().allFinite());
  for (const Eigen::Vector3d& p : area) EXPECT_NEAR(start.height_at(p.x(), p.y()), p.z(), 1e-4);
  // Far from the data the plane continues (the regulariser's null space).
  EXPECT_NEAR(start.height_at(7.0, 0.0), 0.2 * 7.0 + 1.0, 0.05);
}

// --- bad input ----------------------------------------------------------------------------------

void expect_invalid(const std::vector<AreaPoints>& members, const FitOptions& options, const std::string& text) {
  EXPECT_THROW_NAMING((void)fit_primitive_surface(members, test_pad, options), InvalidInput, text);
}

TEST(FitPrimitiveSurface, BadInputGivesInvalidInput) {
  const FitOptions options;
  expect_invalid({}, options, "no member contact area");
  AreaPoints few;
  for (int k = 0; k < 10; ++k) few.emplace_back(0.5 * k - 2, 0.3 * k, 0.1);
  expect_invalid({few}, options, "expected at least 16");
  const AreaPoints tiny = {{0, 0, 0}, {1, 0, 0}};
  expect_invalid(
      {fit_testing::groove_primitive(100)[0], tiny}, options,
      "member contact area 1 of the primitive has 2 points; expected at least FitOptions::min_member_points");
  expect_invalid({fit_testing::groove_primitive(100)[0], AreaPoints{}}, options, "member contact area 1");
  AreaPoints outside = fit_testing::groove_primitive(100)[0];
  outside[7].x() = 9.0;
  expect_invalid({outside}, options, "point 7 at (x, y) = (9");
  AreaPoints nan_point = fit_testing::groove_primitive(100)[0];
  nan_point[3].z() = std::nan("");
  expect_invalid({nan_point}, options, "non-finite");
  FitOptions bad = options;
  bad.resolution_mm = -1;
  expect_invalid(fit_testing::groove_primitive(100), bad, "resolution_mm");
  bad = options;
  bad.smoothness_weight = -1e-5;
  expect_invalid(fit_testing::groove_primitive(100), bad, "smoothness_weight");
  bad = options;
  bad.monotone_margin_mm = 0;
  expect_invalid(fit_testing::groove_primitive(100), bad, "monotone_margin_mm");
  EXPECT_THROW_NAMING((void)fit_primitive_surface(fit_testing::groove_primitive(100), PadSize{-1, 20}, options),
                      InvalidInput, "width_mm = -1");
}

}  // namespace
}  // namespace tipforge
