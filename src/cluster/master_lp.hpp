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

/// One column of the restricted master as `central_duals` sees it.
struct DualColumn {
  const std::vector<int>* members;  ///< member areas (0-based)
  double cost;                      ///< c(S)
  bool support;                     ///< in the support of the restricted master's optimum (kept tight)
};

/// Stabilised pricing duals: among the optimal duals of the restricted master (Σπ + Kμ ≥
/// `objective`, π(S) + μ ≤ c(S) for every column), those maximising the slack δ ∈ [0, `cap`] common
/// to every column outside the support (π(S) + μ + δ ≤ c(S)); a point deep inside the optimal dual
/// face instead of the vertex the simplex returns, so the columns pricing finds there cut the face
/// near its centre (Chebyshev-centre cutting planes). Fills `pi` and `mu` of `out`. False when GLPK
/// reports no optimum.
bool central_duals(int n, int k, const std::vector<DualColumn>& columns, double objective, double cap,
                   MasterSolution& out);

}  // namespace tipforge::cluster_detail
