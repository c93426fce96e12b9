// Eq. 10 solved with NLopt's SLSQP: outer rounds of γ matching, inner solves with fixed matches.

#include "fit_internal.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

namespace tipforge {
namespace fit_detail {
namespace {

constexpr std::ptrdiff_t paper_size = 48;

int coordinate_index(int i, int j, int c) {
  return (i * 4 + j) * 3 + c;
}

/// C(n, k) for n ≤ 5.
constexpr double binomial_table[6][6] = {{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}, {1, 2, 1, 0, 0, 0},
                                         {1, 3, 3, 1, 0, 0}, {1, 4, 6, 4, 1, 0}, {1, 5, 10, 10, 5, 1}};
double binomial(int n, int k) {
  return binomial_table[n][k];
}

}  // namespace

void jacobian_coefficients(const double* x, double* coefficients, double* gradient) {
  std::fill(coefficients, coefficients + 36, 0.0);
  if (gradient) std::fill(gradient, gradient + 36 * paper_size, 0.0);
  const auto x_at = [x](int i, int j) { return x[coordinate_index(i, j, 0)]; };
  const auto y_at = [x](int i, int j) { return x[coordinate_index(i, j, 1)]; };
  // Term x_u · y_v (see BezierPatch::jacobian_bernstein_coefficients) ...
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) {
        for (int l = 0; l < 3; ++l) {
          const int p = i + k;
          const int q = j + l;
          const double c =
              9 * binomial(2, i) * binomial(3, k) / binomial(5, p) * binomial(3, j) * binomial(2, l) / binomial(5, q);
          const double xu = x_at(i + 1, j) - x_at(i, j);
          const double yv = y_at(k, l + 1) - y_at(k, l);
          const int row = p * 6 + q;
          coefficients[row] += c * xu * yv;
          if (gradient) {
            double* g = gradient + row * paper_size;
            g[coordinate_index(i + 1, j, 0)] += c * yv;
            g[coordinate_index(i, j, 0)] -= c * yv;
            g[coordinate_index(k, l + 1, 1)] += c * xu;
            g[coordinate_index(k, l, 1)] -= c * xu;
          }
        }
      }
    }
  }
  // ... minus the term x_v · y_u.
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < 4; ++l) {
          const int p = i + k;
          const int q = j + l;
          const double c =
              9 * binomial(3, i) * binomial(2, k) / binomial(5, p) * binomial(2, j) * binomial(3, l) / binomial(5, q);
          const double xv = x_at(i, j + 1) - x_at(i, j);
          const double yu = y_at(k + 1, l) - y_at(k, l);
          const int row = p * 6 + q;
          coefficients[row] -= c * xv * yu;
          if (gradient) {
            double* g = gradient + row * paper_size;
            g[coordinate_index(i, j + 1, 0)] -= c * yu;
            g[coordinate_index(i, j, 0)] += c * yu;
            g[coordinate_index(k + 1, l, 1)] -= c * xv;
            g[coordinate_index(k, l, 1)] += c * xv;
          }
        }
      }
    }
  }
}

PaperConstraints::PaperConstraints(const PadSize& pad, const FitOptions& options)
    : monotone_margin_(options.monotone_margin_mm),
      jacobian_margin_(options.jacobian_margin_fraction * pad.width_mm * pad.length_mm) {
  const double w = pad.width_mm;
  const double l = pad.length_mm;
  // Eq. 8: the corner control points sit at the pad's corners.
  for (int i : {0, 3}) {
    for (int j : {0, 3}) {
      equalities_.push_back({coordinate_index(i, j, 0), i == 0 ? -w / 2 : w / 2});
      equalities_.push_back({coordinate_index(i, j, 1), j == 0 ? -l / 2 : l / 2});
    }
  }
  if (options.paper_fix_edges) {
    for (int i : {0, 3}) {
      for (int j : {1, 2}) equalities_.push_back({coordinate_index(i, j, 0), i == 0 ? -w / 2 : w / 2});
    }
    for (int j : {0, 3}) {
      for (int i : {1, 2}) equalities_.push_back({coordinate_index(i, j, 1), j == 0 ? -l / 2 : l / 2});
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) monotone_.push_back({coordinate_index(i + 1, j, 0), coordinate_index(i, j, 0)});
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) monotone_.push_back({coordinate_index(i, j + 1, 1), coordinate_index(i, j, 1)});
}

void PaperConstraints::equalities(const double* x, double* result, double* gradient) const {
  if (gradient) std::fill(gradient, gradient + equalities_.size() * paper_size, 0.0);
  for (std::size_t r = 0; r < equalities_.size(); ++r) {
    result[r] = x[equalities_[r].index] - equalities_[r].value;
    if (gradient) gradient[r * paper_size + equalities_[r].index] = 1.0;
  }
}

void PaperConstraints::inequalities(const double* x, double* result, double* gradient) const {
  const std::size_t m = monotone_.size();
  if (gradient) std::fill(gradient, gradient + m * paper_size, 0.0);
  for (std::size_t r = 0; r < m; ++r) {
    result[r] = monotone_margin_ - (x[monotone_[r].high] - x[monotone_[r].low]);
    if (gradient) {
      gradient[r * paper_size + monotone_[r].high] = -1.0;
      gradient[r * paper_size + monotone_[r].low] = 1.0;
    }
  }
  double d[36];
  jacobian_coefficients(x, d, gradient ? gradient + m * paper_size : nullptr);
  for (int r = 0; r < 36; ++r) result[m + r] = jacobian_margin_ - d[r];
  if (gradient) {
    for (int k = 0; k < 36 * paper_size; ++k) gradient[m * paper_size + k] = -gradient[m * paper_size + k];
  }
}

double PaperConstraints::linear_violation(const Eigen::VectorXd& x) const {
  double worst = 0;
  for (const Fixed& f : equalities_) worst = std::max(worst, std::abs(x[f.index] - f.value));
  for (const Monotone& mono : monotone_) {
    worst = std::max(worst, monotone_margin_ - (x[mono.high] - x[mono.low]));
  }
  return worst;
}

double PaperConstraints::jacobian_violation(const Eigen::VectorXd& x) const {
  double d[36];
  jacobian_coefficients(x.data(), d, nullptr);
  double worst = 0;
  for (double c : d) worst = std::max(worst, jacobian_margin_ - c);
  return worst;
}

namespace {

/// Feasibility tolerance of an accepted paper-mode point (eq. 8 and the monotone rows, mm).
constexpr double linear_tolerance = 1e-9;

struct InnerContext {
  const BezierPatch* base = nullptr;
  SurfaceParameterisation parameterisation = SurfaceParameterisation::height_field;
  const MatchedModel* model = nullptr;
  const SmoothnessTerm* smoothness = nullptr;
  const PaperConstraints* constraints = nullptr;  // paper mode only
  double jacobian_tolerance = 0;
  nlopt_opt optimizer = nullptr;
  int evaluations = 0;
  double first_value = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd best_x;
  double best_value = std::numeric_limits<double>::infinity();
  std::string error;
};

double inner_objective(unsigned n, const double* x, double* gradient, void* data) {
  auto* context = static_cast<InnerContext*>(data);
  ++context->evaluations;
  try {
    const Eigen::Map<const Eigen::VectorXd> coordinates(x, n);
    const BezierPatch patch = with_free_coordinates(*context->base, context->parameterisation, coordinates);
    Eigen::VectorXd g;
    Eigen::VectorXd g_smooth;
    const double value =
        context->model->evaluate(patch.control_points(), context->parameterisation, gradient ? &g : nullptr) +
        context->smoothness->evaluate(patch.control_points(), context->parameterisation,
                                      gradient ? &g_smooth : nullptr);
    if (gradient) {
      g += g_smooth;
      std::copy(g.data(), g.data() + n, gradient);
    }
    if (context->evaluations == 1) context->first_value = value;
    bool feasible = std::isfinite(value);
    if (feasible && context->constraints) {
      feasible = context->constraints->linear_violation(coordinates) <= linear_tolerance &&
                 context->constraints->jacobian_violation(coordinates) <= context->jacobian_tolerance;
    }
    if (feasible && value < context->best_value) {
      context->best_value = value;
      context->best_x = coordinates;
    }
    return value;
  } catch (const std::exception& e) {
    // Non-finite trial point: stop this solve, keep the best point found so far.
    context->error = e.what();
    nlopt_force_stop(context->optimizer);
    if (gradient) std::fill(gradient, gradient + n, 0.0);
    return std::numeric_limits<double>::max();
  }
}

void equality_callback(unsigned /*m*/, double* result, unsigned /*n*/, const double* x, double* gradient, void* data) {
  static_cast<const PaperConstraints*>(data)->equalities(x, result, gradient);
}

void inequality_callback(unsigned /*m*/, double* result, unsigned /*n*/, const double* x, double* gradient,
                         void* data) {
  static_cast<const PaperConstraints*>(data)->inequalities(x, result, gradient);
}

struct OptimizerDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using Optimizer = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptimizerDeleter>;

void check(nlopt_result result, const char* what) {
  if (result < 0) {
    throw SolverError(std::string("fit: NLopt could not be set up (") + what + ": " + nlopt_result_to_string(result) +
                      ")");
  }
}

struct InnerResult {
  Eigen::VectorXd x;
  std::string status;
  int evaluations = 0;
  double model_start = 0;  // inner model (with λ·E) at the start
  double model_best = 0;   // inner model (with λ·E) at x
};

/// One SLSQP solve of the inner model with fixed matches plus the smoothness term, from `start`. Returns the best
/// feasible evaluated point (the start when none is better). Paper mode: x, y stay within `xy_step` mm of the start
/// (trust region: the matches are only valid near the surface they were made on).
InnerResult inner_solve(const BezierPatch& base, const PrimitiveMatches& matches, const SmoothnessTerm& smoothness,
                        const FitOptions& options, const PaperConstraints* constraints, const Eigen::VectorXd& start,
                        double xy_step) {
  const MatchedModel model(matches);
  const unsigned n = static_cast<unsigned>(start.size());
  Optimizer optimizer(nlopt_create(NLOPT_LD_SLSQP, n));
  if (!optimizer) throw SolverError("fit: NLopt could not create an SLSQP optimiser");
  InnerContext context;
  context.base = &base;
  context.parameterisation = options.parameterisation;
  context.model = &model;
  context.smoothness = &smoothness;
  context.constraints = constraints;
  context.optimizer = optimizer.get();
  const PadSize& pad = base.pad();
  context.jacobian_tolerance = 1e-9 * pad.width_mm * pad.length_mm;
  check(nlopt_set_min_objective(optimizer.get(), inner_objective, &context), "objective");
  check(nlopt_set_ftol_rel(optimizer.get(), options.inner_relative_tolerance), "ftol_rel");
  check(nlopt_set_xtol_rel(optimizer.get(), 1e-12), "xtol_rel");
  check(nlopt_set_maxeval(optimizer.get(), options.max_inner_evaluations), "maxeval");
  if (constraints) {
    std::vector<double> lower(n, -HUGE_VAL);
    std::vector<double> upper(n, HUGE_VAL);
    for (std::size_t k = 0; k < 16; ++k) {
      lower[3 * k] = std::max(-pad.width_mm, start[static_cast<Eigen::Index>(3 * k)] - xy_step);
      upper[3 * k] = std::min(pad.width_mm, start[static_cast<Eigen::Index>(3 * k)] + xy_step);
      lower[3 * k + 1] = std::max(-pad.length_mm, start[static_cast<Eigen::Index>(3 * k + 1)] - xy_step);
      upper[3 * k + 1] = std::min(pad.length_mm, start[static_cast<Eigen::Index>(3 * k + 1)] + xy_step);
    }
    check(nlopt_set_lower_bounds(optimizer.get(), lower.data()), "lower bounds");
    check(nlopt_set_upper_bounds(optimizer.get(), upper.data()), "upper bounds");
    const std::vector<double> eq_tol(constraints->equality_count(), 1e-12);
    const std::vector<double> ineq_tol(constraints->inequality_count(), 1e-12);
    // NLopt stores the data pointer only; `constraints` outlives the optimiser.
    check(nlopt_add_equality_mconstraint(optimizer.get(), constraints->equality_count(), equality_callback,
                                         const_cast<PaperConstraints*>(constraints), eq_tol.data()),
          "equality constraints (eq. 8)");
    check(nlopt_add_inequality_mconstraint(optimizer.get(), constraints->inequality_count(), inequality_callback,
                                           const_cast<PaperConstraints*>(constraints), ineq_tol.data()),
          "inequality constraints (monotone rows, Jacobian)");
  }
  std::vector<double> x(start.data(), start.data() + n);
  double value = 0;
  const nlopt_result result = nlopt_optimize(optimizer.get(), x.data(), &value);
  InnerResult out;
  out.status = nlopt_result_to_string(result);
  if (!context.error.empty()) out.status += " (" + context.error + ")";
  out.evaluations = context.evaluations;
  out.model_start = context.first_value;
  out.model_best = context.best_x.size() == start.size() ? context.best_value : context.first_value;
  out.x = context.best_x.size() == start.size() ? context.best_x : start;
  return out;
}

}  // namespace
}  // namespace fit_detail

namespace {

/// One outer round's figures at debug level.
void log_round(int round, double objective, double candidate_total, double best_total,
               const fit_detail::InnerResult& inner, bool paper, double xy_step) {
  std::ostringstream message;
  message << "fit: round " << round << ": eq. 10 objective " << objective << " mm^2, with smoothness "
          << candidate_total << " (best " << best_total << "), NLopt " << inner.status << " after " << inner.evaluations
          << " evaluations, inner model " << inner.model_start << " -> " << inner.model_best;
  if (paper) message << ", x-y step " << xy_step << " mm";
  log_debug(message.str());
}

/// The best surface of the outer rounds and its figures into `result` (constraints: paper mode's,
/// else null).
void record_best_surface(const BezierPatch& best, const PrimitiveMatches& best_matches, double best_total,
                         const std::vector<AreaPoints>& members, const fit_detail::PaperConstraints* constraints,
                         FitResult& result) {
  result.surface = best;
  result.objective = best_matches.objective;
  result.smoothness_energy = smoothness_energy(best, result.parameterisation);
  result.total_objective = best_total;
  result.member_objectives = best_matches.member_objectives;
  result.improved = result.total_objective < result.total_objective_start;
  for (const AreaPoints& area : members) result.residuals.push_back(surface_residuals(best, area));
  const std::array<double, 36> d = best.jacobian_bernstein_coefficients();
  result.min_jacobian_coefficient_mm2 = *std::min_element(d.begin(), d.end());
  if (constraints != nullptr) {
    result.max_constraint_violation_mm = constraints->linear_violation(free_coordinates(best, result.parameterisation));
  }
}

}  // namespace

FitResult fit_primitive_surface(const std::vector<AreaPoints>& members, const PadSize& pad, const FitOptions& options) {
  fit_detail::validate_members(members, pad, options);
  const SurfaceParameterisation parameterisation = options.parameterisation;
  const bool paper = parameterisation == SurfaceParameterisation::paper;

  FitResult result;
  result.parameterisation = parameterisation;
  result.flat = evaluate_flat_tip(members, pad, options);
  result.smoothness_lambda_mm2 = smoothness_lambda(pad, members.size(), options.smoothness_weight);
  const fit_detail::SmoothnessTerm smoothness(pad, result.smoothness_lambda_mm2);
  // F = eq. 10 + λ·E of a surface whose eq. 10 matches are `m`.
  const auto total = [&](const BezierPatch& surface, const PrimitiveMatches& m) {
    return m.objective + smoothness.evaluate(surface.control_points(), parameterisation, nullptr);
  };

  SupportOptions support_options = options.support;
  support_options.resolution_mm = options.resolution_mm;
  result.support = compute_pad_support(members, pad, support_options);
  const BezierPatch start = least_squares_height_field(members, pad, options);
  const fit_detail::PrimitiveMatcher matcher(members, pad, options.resolution_mm,
                                             options.fit_on_support ? &result.support : nullptr);
  std::unique_ptr<fit_detail::PaperConstraints> constraints;
  if (paper) constraints = std::make_unique<fit_detail::PaperConstraints>(pad, options);

  BezierPatch best = start;
  PrimitiveMatches best_matches = matcher.match(start);
  double best_total = total(start, best_matches);
  result.objective_start = best_matches.objective;
  result.smoothness_energy_start = smoothness_energy(start, parameterisation);
  result.total_objective_start = best_total;
  Eigen::VectorXd current = free_coordinates(start, parameterisation);
  PrimitiveMatches matches = best_matches;
  result.stop_reason = "the round limit FitOptions::max_outer_rounds was reached";
  if (options.max_outer_rounds == 0) result.stop_reason = "no round requested (FitOptions::max_outer_rounds = 0)";

  double xy_step = options.paper_step_mm;
  for (int round = 1; round <= options.max_outer_rounds; ++round) {
    if (best_total <= 0) {
      result.stop_reason = "the objective is zero";
      break;
    }
    const fit_detail::InnerResult inner =
        fit_detail::inner_solve(start, matches, smoothness, options, constraints.get(), current, xy_step);
    result.outer_rounds = round;
    result.inner_evaluations += inner.evaluations;
    result.round_statuses.push_back(inner.status);
    result.nlopt_status = inner.status;
    const BezierPatch candidate = with_free_coordinates(start, parameterisation, inner.x);
    PrimitiveMatches candidate_matches = matcher.match(candidate);
    const double candidate_total = total(candidate, candidate_matches);
    log_round(round, candidate_matches.objective, candidate_total, best_total, inner, paper, xy_step);
    if (!(candidate_total < best_total)) {
      // Paper mode: the x-y trust region was too wide for the fixed matches; retry it halved.
      if (paper && xy_step / 2 >= options.resolution_mm / 2) {
        xy_step /= 2;
        continue;
      }
      result.stop_reason = "a round did not lower the objective (eq. 10 + smoothness)";
      break;
    }
    const double relative = (best_total - candidate_total) / best_total;
    best = candidate;
    best_matches = candidate_matches;
    best_total = candidate_total;
    current = inner.x;
    matches = std::move(candidate_matches);
    if (relative < options.outer_relative_tolerance) {
      result.stop_reason =
          "a round lowered the objective (eq. 10 + smoothness) by less than FitOptions::outer_relative_tolerance";
      break;
    }
  }

  record_best_surface(best, best_matches, best_total, members, constraints.get(), result);
  return result;
}

}  // namespace tipforge
