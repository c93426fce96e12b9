// Entry points of the clustering stage: input checks, dispatch to the search, result assembly.

#include "tipforge/cluster/clustering.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "cluster_internal.hpp"
#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

using cluster_detail::Budget;
using cluster_detail::SearchOutcome;

void check_shape(const Eigen::MatrixXd& d) {
  if (d.rows() < 1 || d.rows() != d.cols()) {
    std::ostringstream msg;
    msg << "difference matrix: expected a square N x N matrix with N >= 1, got " << d.rows() << " x " << d.cols();
    throw InvalidInput(msg.str());
  }
}

void check_values(const Eigen::MatrixXd& d, double tolerance) {
  const Eigen::Index n = d.rows();
  double scale = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double v = d(i, j);
      if (!std::isfinite(v)) {
        std::ostringstream msg;
        msg << "difference matrix: entry (" << i << ", " << j << ") is " << v << ", expected a finite value";
        throw InvalidInput(msg.str());
      }
      if (v < 0.0) {
        std::ostringstream msg;
        msg << "difference matrix: entry (" << i << ", " << j << ") is " << v << ", expected a non-negative difference";
        throw InvalidInput(msg.str());
      }
      scale = std::max(scale, v);
    }
  }
  const double tol = tolerance * scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::abs(d(i, i)) > tol) {
      std::ostringstream msg;
      msg << "difference matrix: diagonal entry (" << i << ", " << i << ") is " << d(i, i) << ", expected 0 (tolerance "
          << tol << ")";
      throw InvalidInput(msg.str());
    }
    for (Eigen::Index j = i + 1; j < n; ++j) {
      if (std::abs(d(i, j) - d(j, i)) > tol) {
        std::ostringstream msg;
        msg << "difference matrix: entries (" << i << ", " << j << ") = " << d(i, j) << " and (" << j << ", " << i
            << ") = " << d(j, i) << " differ, expected a symmetric matrix (tolerance " << tol << ")";
        throw InvalidInput(msg.str());
      }
    }
  }
}

void check_options(const ClusteringOptions& options) {
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance)) {
    std::ostringstream msg;
    msg << "clustering options: tolerance is " << options.tolerance << ", expected a finite value >= 0";
    throw InvalidInput(msg.str());
  }
  if (std::isnan(options.time_limit_s)) throw InvalidInput("clustering options: time_limit_s is nan, expected seconds");
}

void check_k(int k, Eigen::Index n, const char* name) {
  if (k < 1 || k > n) {
    std::ostringstream msg;
    msg << "clustering: " << name << " is " << k << ", expected 1 <= " << name << " <= N = " << n
        << " (the number of contact areas)";
    throw InvalidInput(msg.str());
  }
}

// Symmetric part with a zero diagonal: Γ of eq. 4 over ordered pairs equals twice the unordered sum
// of this matrix.
Eigen::MatrixXd symmetric_part(const Eigen::MatrixXd& d) {
  Eigen::MatrixXd s = 0.5 * (d + d.transpose());
  s.diagonal().setZero();
  return s;
}

void check_assignment(const Eigen::MatrixXd& d, const std::vector<int>& assignment) {
  check_shape(d);
  if (static_cast<Eigen::Index>(assignment.size()) != d.rows()) {
    std::ostringstream msg;
    msg << "clustering: assignment has " << assignment.size() << " entries, expected N = " << d.rows();
    throw InvalidInput(msg.str());
  }
  for (std::size_t i = 0; i < assignment.size(); ++i) {
    if (assignment[i] < 0) {
      std::ostringstream msg;
      msg << "clustering: assignment[" << i << "] is " << assignment[i] << ", expected a class index >= 0";
      throw InvalidInput(msg.str());
    }
  }
}

double pair_count(const std::vector<int>& sizes) {
  double pairs = 0.0;
  for (int m : sizes) pairs += static_cast<double>(m) * static_cast<double>(m - 1);
  return pairs;
}

ClusteringResult solve(const Eigen::MatrixXd& s, int k, const ClusteringOptions& options) {
  Budget budget(options.node_limit, options.time_limit_s, options.max_stored_nodes);
  ClusteringResult result;
  result.k = k;
  result.search = options.search;

  SearchOutcome outcome;
  std::vector<int> initial;
  if (options.search == ClusteringSearch::branch_and_bound) {
    initial = cluster_detail::heuristic_partition(s, k, options.seed, options.restarts);
    result.initial_upper_bound = 2.0 * cluster_detail::half_objective(s, initial);
    if (budget.time_left()) {
      outcome = cluster_detail::branch_and_bound(s, k, initial, budget);
    } else {
      outcome.assignment = initial;
      outcome.half_objective = cluster_detail::half_objective(s, initial);
      outcome.half_lower_bound = 0.0;
    }
  } else {
    outcome = cluster_detail::uniform_cost(s, k, budget);
    if (!outcome.complete) {  // stopped early: the best partition known is the heuristic one
      initial = cluster_detail::heuristic_partition(s, k, options.seed, options.restarts);
      result.initial_upper_bound = 2.0 * cluster_detail::half_objective(s, initial);
      outcome.assignment = initial;
      outcome.half_objective = cluster_detail::half_objective(s, initial);
    }
  }

  result.assignment = outcome.assignment;
  cluster_detail::canonicalize(result.assignment);
  result.class_sizes.assign(static_cast<std::size_t>(k), 0);
  for (int c : result.assignment) ++result.class_sizes[static_cast<std::size_t>(c)];
  result.objective = 2.0 * cluster_detail::half_objective(s, result.assignment);
  const double pairs = pair_count(result.class_sizes);
  result.w = pairs > 0.0 ? result.objective / pairs : 0.0;
  if (options.search == ClusteringSearch::uniform_cost && outcome.complete)
    result.initial_upper_bound = result.objective;
  result.optimal = outcome.complete;
  result.lower_bound = outcome.complete ? result.objective : std::min(result.objective, 2.0 * outcome.half_lower_bound);
  if (!result.optimal && result.lower_bound >= result.objective * (1.0 - 1e-12)) result.optimal = true;
  result.gap = result.objective - result.lower_bound;
  result.relative_gap = result.objective > 0.0 ? result.gap / result.objective : 0.0;
  result.nodes_expanded = budget.nodes();
  result.stop_reason = result.optimal ? "optimal" : budget.stop_reason();
  result.time_s = budget.elapsed_s();
  return result;
}

}  // namespace

const char* to_string(ClusteringSearch search) {
  switch (search) {
    case ClusteringSearch::branch_and_bound:
      return "branch_and_bound";
    case ClusteringSearch::uniform_cost:
      return "uniform_cost";
  }
  return "unknown";
}

double in_class_difference(const Eigen::MatrixXd& difference, const std::vector<int>& assignment) {
  check_assignment(difference, assignment);
  return 2.0 * cluster_detail::half_objective(symmetric_part(difference), assignment);
}

double mean_in_class_difference(const Eigen::MatrixXd& difference, const std::vector<int>& assignment) {
  const double total = in_class_difference(difference, assignment);
  std::vector<int> sizes;
  for (int c : assignment) {
    if (c >= static_cast<int>(sizes.size())) sizes.resize(static_cast<std::size_t>(c) + 1, 0);
    ++sizes[static_cast<std::size_t>(c)];
  }
  const double pairs = pair_count(sizes);
  return pairs > 0.0 ? total / pairs : 0.0;
}

ClusteringResult cluster_areas(const Eigen::MatrixXd& difference, int k, const ClusteringOptions& options) {
  check_shape(difference);
  check_k(k, difference.rows(), "K");
  check_options(options);
  if (options.validate_input) check_values(difference, options.tolerance);
  return solve(symmetric_part(difference), k, options);
}

ClusteringSweep cluster_all_k(const Eigen::MatrixXd& difference, int k_max, const ClusteringOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_shape(difference);
  check_k(k_max, difference.rows(), "k_max");
  check_options(options);
  if (options.validate_input) check_values(difference, options.tolerance);
  const Eigen::MatrixXd s = symmetric_part(difference);
  ClusteringSweep sweep;
  for (int k = 1; k <= k_max; ++k) {
    sweep.results.push_back(solve(s, k, options));
    sweep.w.push_back(sweep.results.back().w);
    sweep.all_optimal = sweep.all_optimal && sweep.results.back().optimal;
  }
  sweep.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sweep;
}

}  // namespace tipforge
