// Entry points of the clustering stage: input checks, dispatch to the search, result assembly.

#include "tipforge/cluster/clustering.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>

#include <unistd.h>

#include "cluster_internal.hpp"
#include "sdp_bound.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/parallel.hpp"

namespace tipforge {
namespace {

using cluster_detail::Budget;
using cluster_detail::SearchOutcome;

// A semidefinite bound within this relative distance of the incumbent proves it optimal: the
// tolerance branch-and-price proves to (GLPK's), far above the certified bound's rounding.
constexpr double sdp_proof_tolerance = 1e-9;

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
  if (!(options.relative_gap_goal >= 0.0 && options.relative_gap_goal < 1.0)) {
    std::ostringstream msg;
    msg << "clustering options: relative_gap_goal is " << options.relative_gap_goal << ", expected 0 <= goal < 1";
    throw InvalidInput(msg.str());
  }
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

// One progress line per K on a terminal: rewritten in place at most every 0.25 s and ended when the
// K is done; with several K at once (shared terminal) a full line every 2 s instead.
class ProgressLine {
 public:
  ProgressLine(int k, bool enabled, bool shared)
      : k_(k), enabled_(enabled && isatty(fileno(stderr)) != 0), shared_(shared) {}

  void update(double half_lb, double half_ub, bool force = false) {
    if (!enabled_) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (!force && t - last_ < (shared_ ? 2.0 : 0.25)) return;
    last_ = t;
    const double gap = half_ub > 0.0 ? std::max(0.0, (half_ub - half_lb) / half_ub) : 0.0;
    static std::mutex terminal;
    const std::lock_guard<std::mutex> lock(terminal);
    std::fprintf(stderr, "%sclustering K = %d: %7.1f s, bound %.6g, best %.6g, gap %.3f %%%s", shared_ ? "" : "\r", k_,
                 t, 2.0 * half_lb, 2.0 * half_ub, 100.0 * gap, shared_ ? "\n" : "   ");
    std::fflush(stderr);
  }
  void finish(double half_lb, double half_ub) {
    if (!enabled_) return;
    update(half_lb, half_ub, true);
    if (!shared_) std::fputc('\n', stderr);
  }

 private:
  int k_;
  bool enabled_;
  bool shared_;
  double last_ = -1.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// What the searches of one K produced, before the result is assembled.
struct Searched {
  SearchOutcome outcome;
  double initial_half = 0.0;
  std::int64_t nodes = 0;
  std::string stop_reason;
  std::string method;
  cluster_detail::BranchAndPriceStats bp;
};

double seconds_left(const ClusteringOptions& options, double elapsed) {
  if (options.time_limit_s <= 0.0) return 0.0;  // unlimited
  return std::max(1e-9, options.time_limit_s - elapsed);
}

Searched run_uniform_cost(const Eigen::MatrixXd& s, int k, const ClusteringOptions& options) {
  Searched r;
  Budget budget(options.node_limit, options.time_limit_s, options.max_stored_nodes);
  r.outcome = cluster_detail::uniform_cost(s, k, budget);
  r.method = "uniform_cost";
  if (!r.outcome.complete) {  // stopped early: the best partition known is the heuristic one
    const std::vector<int> initial = cluster_detail::heuristic_partition(s, k, options.seed, options.restarts);
    r.initial_half = cluster_detail::half_objective(s, initial);
    r.outcome.assignment = initial;
    r.outcome.half_objective = r.initial_half;
  } else {
    r.initial_half = r.outcome.half_objective;
  }
  r.nodes = budget.nodes();
  r.stop_reason = budget.stop_reason();
  return r;
}

// Whether the semidefinite bound runs for this K (ClusteringOptions::sdp_bound).
bool wants_sdp(const Eigen::MatrixXd& s, int k, const ClusteringOptions& options) {
  if (!options.sdp_bound || k < 2 || s.rows() <= k) return false;
  return k == 2 || s.rows() >= static_cast<Eigen::Index>(options.sdp_areas_per_class) * k;
}

// The certified semidefinite bound (sdp_bound.hpp) when it beats the bound so far; it proves the
// incumbent optimal when it reaches it within the relative 1e-9 branch-and-price proves to.
void add_sdp_bound(const Eigen::MatrixXd& s, int k, const ClusteringOptions& options, double seconds, Searched& r) {
  cluster_detail::SdpBoundLimits limits;
  limits.rounds = std::max(1, options.sdp_rounds);
  limits.cuts_per_area = std::max(1, options.sdp_cuts_per_area);
  limits.time_limit_s = options.time_limit_s > 0.0 ? seconds : 0.0;
  const double proof_half = r.outcome.half_objective * (1.0 - sdp_proof_tolerance);
  limits.stop_at_half = std::min(proof_half, r.outcome.half_objective * (1.0 - options.relative_gap_goal));
  const cluster_detail::SdpBoundResult sdp = cluster_detail::partition_sdp_bound(s, k, limits);
  if (!sdp.ran) {
    log_debug("clustering K = " + std::to_string(k) + ": no semidefinite bound: " + sdp.note);
    return;
  }
  if (sdp.half_lower_bound <= r.outcome.half_lower_bound) return;
  r.outcome.half_lower_bound = std::min(sdp.half_lower_bound, r.outcome.half_objective);
  r.method = "sdp";
  if (sdp.half_lower_bound >= proof_half) {
    r.outcome.half_lower_bound = r.outcome.half_objective;
    r.outcome.complete = true;
    r.stop_reason = "optimal";
  }
}

// Whether the bound so far meets ClusteringOptions::relative_gap_goal (then the later searches are
// skipped; a proof is never "within the goal": it has its own stop reason).
bool within_gap_goal(const Searched& r, const ClusteringOptions& options) {
  if (options.relative_gap_goal <= 0.0 || r.outcome.complete) return false;
  const double gap = r.outcome.half_objective - r.outcome.half_lower_bound;
  return gap <= options.relative_gap_goal * r.outcome.half_objective;
}

// Depth-first branch-and-bound and / or branch-and-price from the k-medoids partition.
Searched run_exact(const Eigen::MatrixXd& s, int k, const ClusteringOptions& options, ProgressLine& line) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  Searched r;
  const std::vector<int> initial = cluster_detail::heuristic_partition(s, k, options.seed, options.restarts);
  r.initial_half = cluster_detail::half_objective(s, initial);
  r.outcome.assignment = initial;
  r.outcome.half_objective = r.initial_half;
  if (k <= 1 || k >= s.rows()) r.method = "trivial";
  const bool dfs = options.search != ClusteringSearch::branch_and_price;
  const bool bp = options.search != ClusteringSearch::branch_and_bound;
  std::int64_t nodes_left = options.node_limit;
  if (dfs) {
    std::int64_t limit = options.node_limit;
    if (bp) {
      const std::int64_t budget = s.rows() >= 25 * static_cast<Eigen::Index>(k) ? options.dfs_node_budget_large_classes
                                                                                : options.dfs_node_budget;
      limit = limit > 0 ? std::min(limit, budget) : budget;
    }
    Budget budget(limit, seconds_left(options, elapsed()), options.max_stored_nodes);
    if (budget.time_left()) r.outcome = cluster_detail::branch_and_bound(s, k, initial, budget);
    r.nodes += budget.nodes();
    r.stop_reason = budget.stop_reason();
    if (r.method.empty()) r.method = "branch_and_bound";
    if (nodes_left > 0) nodes_left = std::max<std::int64_t>(1, nodes_left - budget.nodes());
    line.update(r.outcome.half_lower_bound, r.outcome.half_objective);
  }
  if (bp && !r.outcome.complete && !within_gap_goal(r, options) && wants_sdp(s, k, options)) {
    add_sdp_bound(s, k, options, seconds_left(options, elapsed()), r);
    line.update(r.outcome.half_lower_bound, r.outcome.half_objective);
  }
  if (bp && within_gap_goal(r, options)) {
    r.stop_reason = "gap goal";
    return r;
  }
  if (bp && !r.outcome.complete) {
    Budget budget(nodes_left, seconds_left(options, elapsed()), options.max_stored_nodes);
    const cluster_detail::ProgressFn progress = [&](double lb, double ub) { line.update(lb, ub); };
    if (budget.time_left()) {
      const SearchOutcome priced = cluster_detail::branch_and_price(
          s, k, r.outcome.assignment, budget, progress, options.stabilise_after_nodes, options.dual_smoothing, r.bp);
      const double lb = std::max(priced.half_lower_bound, r.outcome.half_lower_bound);
      if (priced.complete || priced.half_lower_bound >= r.outcome.half_lower_bound || r.method.empty())
        r.method = k <= 1 || k >= s.rows() ? "trivial" : "branch_and_price";
      r.outcome = priced.half_objective <= r.outcome.half_objective ? priced : r.outcome;
      r.outcome.half_lower_bound = std::min(lb, r.outcome.half_objective);
      r.outcome.complete = priced.complete;
    }
    r.nodes += budget.nodes();
    r.stop_reason = budget.stop_reason();
  }
  return r;
}

ClusteringResult solve(const Eigen::MatrixXd& s, int k, const ClusteringOptions& options, bool shared_terminal) {
  const auto start = std::chrono::steady_clock::now();
  ProgressLine line(k, options.progress, shared_terminal);
  const Searched searched = options.search == ClusteringSearch::uniform_cost ? run_uniform_cost(s, k, options)
                                                                             : run_exact(s, k, options, line);
  const SearchOutcome& outcome = searched.outcome;
  ClusteringResult result;
  result.k = k;
  result.search = options.search;
  result.method = searched.method;
  result.initial_upper_bound = 2.0 * searched.initial_half;
  result.assignment = outcome.assignment;
  cluster_detail::canonicalize(result.assignment);
  result.class_sizes.assign(static_cast<std::size_t>(k), 0);
  for (int c : result.assignment) ++result.class_sizes[static_cast<std::size_t>(c)];
  result.objective = 2.0 * cluster_detail::half_objective(s, result.assignment);
  const double pairs = pair_count(result.class_sizes);
  result.w = pairs > 0.0 ? result.objective / pairs : 0.0;
  result.optimal = outcome.complete;
  result.lower_bound = outcome.complete ? result.objective : std::min(result.objective, 2.0 * outcome.half_lower_bound);
  if (!result.optimal && result.lower_bound >= result.objective * (1.0 - 1e-12)) result.optimal = true;
  result.gap = result.objective - result.lower_bound;
  result.relative_gap = result.objective > 0.0 ? result.gap / result.objective : 0.0;
  result.nodes_expanded = searched.nodes;
  result.bp_nodes = searched.bp.nodes;
  result.columns = searched.bp.columns;
  result.root_lower_bound = 2.0 * searched.bp.root_half_bound;
  result.stop_reason = result.optimal ? "optimal" : searched.stop_reason;
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  line.finish(0.5 * result.lower_bound, 0.5 * result.objective);
  return result;
}

}  // namespace

const char* to_string(ClusteringSearch search) {
  switch (search) {
    case ClusteringSearch::branch_and_bound:
      return "branch_and_bound";
    case ClusteringSearch::uniform_cost:
      return "uniform_cost";
    case ClusteringSearch::automatic:
      return "automatic";
    case ClusteringSearch::branch_and_price:
      return "branch_and_price";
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
  return solve(symmetric_part(difference), k, options, false);
}

ClusteringSweep cluster_all_k(const Eigen::MatrixXd& difference, int k_max, const ClusteringOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_shape(difference);
  check_k(k_max, difference.rows(), "k_max");
  check_options(options);
  if (options.validate_input) check_values(difference, options.tolerance);
  const Eigen::MatrixXd s = symmetric_part(difference);
  ClusteringSweep sweep;
  sweep.results.resize(static_cast<std::size_t>(k_max));
  // Each K is an independent, deterministic search: workers take the next K, so the results do not
  // depend on the thread count (only the wall time does).
  const unsigned threads =
      std::min(resolve_thread_count(static_cast<unsigned>(std::max(0, options.threads))), static_cast<unsigned>(k_max));
  parallel_for(static_cast<std::size_t>(k_max), threads,
               [&](std::size_t i) { sweep.results[i] = solve(s, static_cast<int>(i) + 1, options, threads > 1); });
  for (const ClusteringResult& r : sweep.results) {
    sweep.w.push_back(r.w);
    sweep.all_optimal = sweep.all_optimal && r.optimal;
  }
  sweep.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sweep;
}

}  // namespace tipforge
