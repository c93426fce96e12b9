#pragma once
// Private pieces of the clustering module. Every routine works on the symmetric matrix S (the
// symmetric part of the difference matrix) and on HALF objectives: Σ over unordered pairs j < k in
// the same class of S(j, k). The public objective Σ Γ(Q_i) of eq. 4 is twice that.

#include <Eigen/Core>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tipforge::cluster_detail {

/// Node and time budget shared by the heuristic and the searches of one K.
class Budget {
 public:
  Budget(std::int64_t node_limit, double time_limit_s, std::int64_t max_stored_nodes);

  /// Counts one expanded node; returns false (and remembers why) once a limit is reached. The clock
  /// is read every 1024 nodes.
  bool expand();
  /// Reads the clock now; false (and remembers why) when the time limit is reached.
  bool time_left();
  /// Uniform-cost search: false (and remembers why) when `stored` exceeds the memory limit.
  bool may_store(std::int64_t stored);

  [[nodiscard]] bool stopped() const { return !stop_reason_.empty(); }
  [[nodiscard]] const std::string& stop_reason() const { return stop_reason_; }
  [[nodiscard]] std::int64_t nodes() const { return nodes_; }
  [[nodiscard]] double elapsed_s() const;

 private:
  std::int64_t node_limit_;
  double time_limit_s_;
  std::int64_t max_stored_nodes_;
  std::int64_t nodes_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::string stop_reason_;
};

/// What a search returns (half objectives).
struct SearchOutcome {
  std::vector<int> assignment;    ///< best partition found (may be empty for a stopped uniform-cost search)
  double half_objective = 0.0;    ///< its half objective
  double half_lower_bound = 0.0;  ///< proven lower bound on the optimal half objective
  bool complete = false;          ///< the search ran to completion (the partition is optimal)
};

/// Half objective Σ_{j<k, same class} S(j,k).
double half_objective(const Eigen::MatrixXd& s, const std::vector<int>& assignment);

/// Renumbers classes in order of first appearance.
void canonicalize(std::vector<int>& assignment);

/// Best-improvement local search on the half objective with single moves (never emptying a class)
/// and swaps between classes; keeps exactly k non-empty classes.
/// \pre assignment has k non-empty classes 0 … k−1
void local_search(const Eigen::MatrixXd& s, int k, std::vector<int>& assignment);

/// k-medoids (PAM: BUILD + SWAP, then `restarts − 1` runs from random medoids), each followed by
/// local search; returns the best partition (exactly k non-empty classes).
/// \pre 1 ≤ k ≤ N
std::vector<int> heuristic_partition(const Eigen::MatrixXd& s, int k, std::uint64_t seed, int restarts);

/// Repetitive depth-first branch-and-bound (exact). `initial` is a partition with k classes used as
/// the first upper bound of the full problem.
SearchOutcome branch_and_bound(const Eigen::MatrixXd& s, int k, const std::vector<int>& initial, Budget& budget);

/// Called by branch-and-price whenever its bound or best value moves (half objectives).
using ProgressFn = std::function<void(double half_lower_bound, double half_upper_bound)>;

/// Counters of one branch-and-price run.
struct BranchAndPriceStats {
  std::int64_t nodes = 0;        ///< branch-and-price tree nodes solved
  std::int64_t columns = 0;      ///< classes generated (pool size, initial partition included)
  std::int64_t lp_solves = 0;    ///< master LP solves
  double root_half_bound = 0.0;  ///< bound of the root node (the set-partitioning LP optimum when converged)
};

/// Branch-and-price on the set-partitioning relaxation (branch_and_price.cpp). `initial` (k classes)
/// is the first incumbent and seeds the column pool. Pricing nodes count in `budget`.
/// `stabilise_after_nodes`, `dual_smoothing`: as in `ClusteringOptions`.
SearchOutcome branch_and_price(const Eigen::MatrixXd& s, int k, const std::vector<int>& initial, Budget& budget,
                               const ProgressFn& progress, std::int64_t stabilise_after_nodes, double dual_smoothing,
                               BranchAndPriceStats& stats);

/// Uniform-cost search of Algorithm 1 (exact, no heuristic).
SearchOutcome uniform_cost(const Eigen::MatrixXd& s, int k, Budget& budget);

}  // namespace tipforge::cluster_detail
