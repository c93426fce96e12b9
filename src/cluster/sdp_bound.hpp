#pragma once
// Lower bound for exactly K classes from the semidefinite relaxation of the minimum K-partition
// (Frieze and Jerrum; for K = 2 the max-cut form) with triangle, pair and clique cuts, solved by
// CSDP's `csdp` program (docs/design-notes.md, "Clustering bound").
//
// A K-partition is X with X_ij = 1 when i, j share a class and −1/(K − 1) otherwise; X ⪰ 0 (the
// classes as the vertices of a regular simplex). Y = (1 + (K − 1) X)/K is 1 inside a class, 0
// across, and the half objective is
//   Σ_{i<j} S(i, j) Y_ij = Σ_{i<j} S(i, j)/K − max tr(C X),  C_ij = −(K − 1)/(2K) S(i, j) (i ≠ j).
// Relaxation: X ⪰ 0, X_ii = 1 and inequalities every partition satisfies: the triangles
// Y_ij + Y_jk − Y_ik ≤ 1, the pairs X_ij ≥ −1/(K − 1) (K ≥ 3) and the cliques Σ_{i<j∈Q} Y_ij ≥ 1
// over any K + 1 areas Q (pigeonhole; Ghaddar, Anjos and Liers 2011). The bound is certified from
// CSDP's dual solution (y for the diagonal, w ≥ 0 for the cuts Σ a X ≥ r) independently of its
// accuracy:
//   max tr(C X) ≤ Σ y_i − Σ w_p r_p + N · λ_max(C − Diag(y) + Σ_p w_p A_p)
// for every feasible X, so a poor or wrong solution only weakens the bound.

#include <Eigen/Core>

#include <limits>
#include <string>

namespace tipforge::cluster_detail {

/// Limits of `partition_sdp_bound`.
struct SdpBoundLimits {
  /// SDP solves: the first without cuts, each later one without the cuts whose multiplier vanished and
  /// with the most violated new ones; fewer when no cut is violated.
  int rounds = 3;
  int cuts_per_area = 5;       ///< most violated cuts added per round, per area
  double time_limit_s = 60.0;  ///< wall-clock limit (a running csdp is stopped), ≤ 0 = unlimited
  /// No further round once the bound reaches this (e.g. the incumbent's half objective, less the
  /// proof tolerance). Default +∞.
  double stop_at_half = std::numeric_limits<double>::infinity();
};

/// What `partition_sdp_bound` did.
struct SdpBoundResult {
  bool ran = false;               ///< csdp was found and at least one solve gave a certified bound
  double half_lower_bound = 0.0;  ///< certified lower bound on the half objective (valid when ran)
  int rounds = 0;                 ///< solves that gave a certified bound
  int cuts = 0;                   ///< cuts in the last solve
  std::string note;               ///< why it did not run or stopped early (empty otherwise)
};

/// Path of the `csdp` program on PATH, or empty when there is none.
std::string find_csdp();

/// Certified lower bound on min over partitions of the N areas into K classes of the half objective
/// Σ_{i<j same class} s(i, j) (`s` symmetric, zero diagonal, non-negative, 2 ≤ K < N). Runs `csdp`
/// in a private temporary folder with OMP_NUM_THREADS=1, so the result does not depend on the
/// machine's cores; the number of rounds and cuts is fixed, so the bound is deterministic unless
/// the time limit stops a solve.
SdpBoundResult partition_sdp_bound(const Eigen::MatrixXd& s, int k, const SdpBoundLimits& limits);

}  // namespace tipforge::cluster_detail
