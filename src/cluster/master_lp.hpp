#pragma once
// Restricted master LP of the set-partitioning relaxation (GLPK stays inside master_lp.cpp):
//   min Σ_S c(S) x_S   s.t.   Σ_{S ∋ i} x_S = 1 for every area i,   Σ_S x_S = K,   x ≥ 0,
// plus one artificial column per row at a cost `big_m` so that every restricted master is feasible
// (a branch may leave the pool without a partition). Row duals: π_i and μ.

#include <memory>
#include <vector>

namespace tipforge::cluster_detail {

/// The LP solution read back after `MasterLp::solve`.
struct MasterSolution {
  double objective = 0.0;
  std::vector<double> pi;   ///< dual of each area's row
  double mu = 0.0;          ///< dual of the row Σ x = K
  std::vector<double> x;    ///< value of each added column, in order of addition
  double artificial = 0.0;  ///< sum of the artificial columns' values
};

/// GLPK restricted master problem for N areas and K classes.
class MasterLp {
 public:
  MasterLp(int n, int k, double big_m);
  ~MasterLp();
  MasterLp(const MasterLp&) = delete;
  MasterLp& operator=(const MasterLp&) = delete;

  /// Appends a column with the given member areas (0-based) and cost.
  void add_column(const std::vector<int>& members, double cost);
  /// Solves by primal simplex from the previous basis; false when GLPK reports no optimum.
  bool solve(MasterSolution& out);
  [[nodiscard]] int columns() const { return columns_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_;
  int columns_ = 0;
};

}  // namespace tipforge::cluster_detail
