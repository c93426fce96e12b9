#pragma once
/// \file
/// Exact clustering of contact areas into contact primitives (paper §III-B, Algorithm 1).
///
/// Pure algorithm on a difference matrix, no geometry. The input is the N×N matrix of pairwise
/// differences γ(C_j, C_k) of eq. 3 (symmetric, zero diagonal, non-negative; units of γ, i.e. mm²).
/// The in-class difference of a class Q is Γ(Q) = Σ over ORDERED pairs j ≠ k in Q of γ(C_j, C_k)
/// (eq. 4), i.e. twice the sum over unordered pairs. Clustering minimises Σ_i Γ(Q_i) over all
/// partitions of the N areas into EXACTLY K non-empty classes (docs/architecture.md, "Clustering").
///
/// Exact searches offered:
/// - `ClusteringSearch::automatic` (default): the depth-first branch-and-bound below with a node
///   budget (it wins on small instances), then, when that did not prove the optimum,
///   branch-and-price from its best partition.
/// - `ClusteringSearch::branch_and_bound`: depth-first branch-and-bound over the assignment tree
///   with an admissible lower bound, a static variable ordering and an initial upper bound from
///   k-medoids (PAM, seeded restarts) plus local search.
/// - `ClusteringSearch::branch_and_price`: the set-partitioning LP relaxation (one column per class,
///   cost Γ of the class) solved by column generation with GLPK, an exact pricing search, and
///   Ryan–Foster branching on pairs of areas (docs/design-notes.md, "Clustering bound").
/// - `ClusteringSearch::uniform_cost`: the paper's Algorithm 1, a uniform-cost (Dijkstra) search over
///   the assignment tree, area 1, 2, … in input order, edge cost S(e) of eq. 5.
/// All return the same optimal objective. Each stops at the node or time limit and then returns the
/// best partition known, a proven lower bound and `optimal = false`.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace tipforge {

/// Which exact search `cluster_areas` runs.
enum class ClusteringSearch {
  /// branch_and_bound for at most `ClusteringOptions::dfs_node_budget` nodes, then branch_and_price
  /// from its incumbent when that did not prove the optimum (default).
  automatic,
  /// Depth-first branch-and-bound (fast, exact). Lower bound of a partial assignment = its cost so
  /// far + for each unassigned area the cheapest cost against the current members of one class
  /// (0 while a class is still unopened) + the proven optimum of the unassigned areas among
  /// themselves (computed first, for every suffix of the variable order: "repetitive"
  /// branch-and-bound). Areas are ordered by decreasing total difference to the other areas (the
  /// most distant first), so the bound is tight near the root.
  branch_and_bound,
  /// The paper's Algorithm 1: uniform-cost search with symmetry breaking and no heuristic. Its
  /// memory grows with the number of partial assignments cheaper than the optimum.
  uniform_cost,
  /// Column generation on the set-partitioning relaxation, exact pricing, Ryan–Foster branching
  /// (best bound first). Strong bound: proves K ≤ 6 on 60 real contact areas.
  branch_and_price,
};

/// Options of `cluster_areas` and `cluster_all_k`. Defaults are in the member initialisers.
struct ClusteringOptions {
  /// Search strategy; default automatic.
  ClusteringSearch search = ClusteringSearch::automatic;
  /// Maximum number of search-tree nodes expanded (children generated; for branch-and-price the
  /// nodes of its pricing searches) per K; ≤ 0 = unlimited. Default 50 000 000.
  std::int64_t node_limit = 50'000'000;
  /// Wall-clock limit of one K (heuristic + search), seconds; ≤ 0 = unlimited. Default 60 s.
  double time_limit_s = 60.0;
  /// automatic and branch_and_price: stop a K once its relative gap (objective − lower
  /// bound)/objective is at most this: the later searches (the semidefinite bound,
  /// branch-and-price) are skipped and the
  /// semidefinite bound stops its rounds there; the result then says `optimal` false (unless
  /// proven) with `stop_reason` "gap goal". Checked between the searches, not inside
  /// branch-and-price. 0 = prove every K (default).
  double relative_gap_goal = 0.0;
  /// automatic only: node budget of the depth-first branch-and-bound before branch-and-price takes
  /// over. Default 50 000 (about 10 ms).
  std::int64_t dfs_node_budget = 50'000;
  /// automatic only: the depth-first budget instead when classes are large, N ≥ 25 K (there the
  /// pricing of branch-and-price is hard and the depth-first search often proves K = 2 alone).
  /// Default 10 000 000 (about 3 s).
  std::int64_t dfs_node_budget_large_classes = 10'000'000;
  /// automatic and branch_and_price: once one exact pricing search of branch-and-price expands more
  /// than this many nodes, the rest of that K prices at central duals of the restricted master (the
  /// centre of its optimal dual face, docs/design-notes.md "Clustering bound") instead of the simplex
  /// vertex; 0 = from the start, < 0 = never. The optimum is the same either way. Default 20 000
  /// (on small instances the vertex is cheap to price and the central LP only adds work).
  std::int64_t stabilise_after_nodes = 20'000;
  /// automatic and branch_and_price, once pricing at central duals: price at α · (the duals of the
  /// best bound so far) + (1 − α) · (the central duals) instead (in-out separation,
  /// docs/design-notes.md "Clustering bound"), α = this; 0 = at the central duals. The optimum is
  /// the same. Default 0.7 (60 real areas: K = 4 proven in 0.72 M pricing nodes instead of 2.39 M;
  /// K = 3 within 2.0 % at 2 M nodes instead of 3.5 %; docs/benchmarks.md).
  double dual_smoothing = 0.7;
  /// automatic and branch_and_price: when the depth-first search did not prove K, bound it by the
  /// semidefinite relaxation of the minimum K-partition (Frieze–Jerrum; max-cut for K = 2) with
  /// triangle, pair and clique cuts (docs/design-notes.md, "Clustering bound"), solved by CSDP's
  /// `csdp` program (Debian package coinor-csdp) when it is on PATH, before branch-and-price. The
  /// bound is certified from its dual solution; when it reaches the incumbent (to a relative 1e-9)
  /// it proves it and branch-and-price does not run. Runs for K = 2 and for K ≥ 3 with
  /// N ≥ `sdp_areas_per_class` · K. The result's `method` is "sdp" when that bound is the best one.
  /// Default true.
  bool sdp_bound = true;
  /// K ≥ 3: the semidefinite bound runs when N ≥ this · K (large classes, where the pricing of
  /// branch-and-price is hard: 60 areas K ≤ 3, 108 areas K ≤ 6); ≤ 0 = every K. Default 16.
  int sdp_areas_per_class = 16;
  /// SDP solves of that bound: the first without cuts, each later one without the cuts whose dual
  /// multiplier vanished and with `sdp_cuts_per_area` · N more of the most violated ones; it stops
  /// earlier when no cut is violated, when the bound reaches the incumbent or at the time limit.
  /// Default 20 (108 real areas, K = 4: gap 0.93 % after 10 solves, 0.05 % after 15; the time
  /// limit stops it first on a loaded machine).
  int sdp_rounds = 20;
  /// Cuts added per SDP round, per area. Default 5.
  int sdp_cuts_per_area = 5;
  /// `cluster_all_k` only: worker threads, each solving one K at a time; 0 = all cores. Results do
  /// not depend on it (each K is deterministic). Default 0.
  int threads = 0;
  /// Print a progress line per K (elapsed time, bound, gap) on stderr when stderr is a terminal.
  /// Default true.
  bool progress = true;
  /// Uniform-cost search only: maximum number of tree nodes held in memory (each stores its
  /// assignment packed in ⌈log2 K⌉ bits per area, e.g. 8 bytes for N = 30, K = 4, plus 16 bytes per
  /// queue entry); reaching it stops the search like the node limit. Default 20 000 000.
  std::int64_t max_stored_nodes = 20'000'000;
  /// Seed of the k-medoids restarts (std::mt19937_64). Default 1.
  std::uint64_t seed = 1;
  /// Number of k-medoids runs for the initial upper bound: one from the PAM BUILD step, the rest
  /// from random medoids. Default 8; values < 1 are treated as 1.
  int restarts = 8;
  /// Check the matrix values: finite, non-negative, symmetric and zero diagonal within `tolerance`.
  /// The shape (square, N ≥ 1) and K are always checked. Default true.
  bool validate_input = true;
  /// Relative tolerance of the symmetry and zero-diagonal checks: |D(j,k) − D(k,j)| and |D(j,j)|
  /// must be ≤ tolerance · max(1, max |D|). Default 1e-9.
  double tolerance = 1e-9;
};

/// Outcome of clustering for one K.
struct ClusteringResult {
  /// Number of classes K.
  int k = 0;
  /// Class index (0 … K−1) of each area, classes numbered in order of first appearance
  /// (area 0 is in class 0, the first area not in class 0 is in class 1, …).
  std::vector<int> assignment;
  /// Number of areas in each class (all ≥ 1, summing to N).
  std::vector<int> class_sizes;
  /// Σ_i Γ(Q_i) of `assignment` (eq. 4 summed over the classes), units of γ.
  double objective = 0.0;
  /// W(K) = Σ Γ(Q_i) / Σ |Q_i|(|Q_i|−1), the mean in-class pairwise difference (0 when every class is
  /// a singleton), units of γ.
  double w = 0.0;
  /// Proven lower bound on the optimal objective (= objective when optimal; branch-and-price proves
  /// to a relative 1e-9, the LP tolerance).
  double lower_bound = 0.0;
  /// objective − lower_bound (≥ 0; 0 when optimal).
  double gap = 0.0;
  /// gap / objective (0 when the objective is 0).
  double relative_gap = 0.0;
  /// True when the search proved `objective` optimal (to a relative 1e-12; 1e-9 for branch-and-price
  /// and sdp).
  bool optimal = false;
  /// Objective of the initial k-medoids + local-search partition (branch_and_bound; for
  /// uniform_cost only when the search stopped early, otherwise equal to `objective`).
  double initial_upper_bound = 0.0;
  /// Search-tree nodes expanded (all repetitive sub-searches included for branch_and_bound).
  std::int64_t nodes_expanded = 0;
  /// Wall-clock time of this K, seconds.
  double time_s = 0.0;
  /// The search that was asked for.
  ClusteringSearch search = ClusteringSearch::automatic;
  /// Which method proved the optimum or, when not proven, gave the lower bound: "trivial" (K = 1 or
  /// K = N), "branch_and_bound", "uniform_cost", "branch_and_price" or "sdp" (the semidefinite bound,
  /// `ClusteringOptions::sdp_bound`).
  std::string method;
  /// Branch-and-price: tree nodes solved (0 when it did not run).
  std::int64_t bp_nodes = 0;
  /// Branch-and-price: classes (LP columns) generated.
  std::int64_t columns = 0;
  /// Branch-and-price: the root bound, Σ Γ units (the set-partitioning LP optimum when converged).
  double root_lower_bound = 0.0;
  /// Why the search stopped: "optimal", "node limit", "time limit", "memory limit" or "gap goal"
  /// (`ClusteringOptions::relative_gap_goal`).
  std::string stop_reason;
};

/// Results of `cluster_all_k` for K = 1 … k_max.
struct ClusteringSweep {
  /// results[K−1] is the result for K.
  std::vector<ClusteringResult> results;
  /// w[K−1] = W(K) of results[K−1] (the curve the elbow method reads).
  std::vector<double> w;
  /// True when every result is proven optimal.
  bool all_optimal = true;
  /// Total wall-clock time, seconds.
  double time_s = 0.0;
};

/// Partitions the N areas into exactly `k` non-empty classes minimising Σ_i Γ(Q_i) (eq. 4,
/// Algorithm 1). Single-threaded and deterministic for a given seed (up to where a time limit stops).
/// \param difference N×N matrix of γ (eq. 3); the symmetric part (D + Dᵀ)/2 is used, the diagonal
///        is ignored.
/// \pre 1 ≤ k ≤ N
/// \throws InvalidInput when the matrix is empty or not square, when k is outside [1, N], or (with
///         `validate_input`) when an entry is not finite, negative, or the matrix is not symmetric
///         or has a non-zero diagonal; the message names the entry and what was expected.
[[nodiscard]] ClusteringResult cluster_areas(const Eigen::MatrixXd& difference, int k,
                                             const ClusteringOptions& options = {});

/// Runs `cluster_areas` for every K = 1 … k_max (each K with its own limits, up to
/// `ClusteringOptions::threads` K at once) and collects W(K).
/// \pre 1 ≤ k_max ≤ N
/// \throws InvalidInput as `cluster_areas`, or when k_max is outside [1, N]
[[nodiscard]] ClusteringSweep cluster_all_k(const Eigen::MatrixXd& difference, int k_max,
                                            const ClusteringOptions& options = {});

/// Σ_i Γ(Q_i) of a given partition (eq. 4): twice the sum of difference(j, k) over unordered pairs
/// j < k in the same class (symmetric part of the matrix).
/// \pre assignment.size() == N and every entry ≥ 0
/// \throws InvalidInput when the sizes disagree or a class index is negative
[[nodiscard]] double in_class_difference(const Eigen::MatrixXd& difference, const std::vector<int>& assignment);

/// W of a given partition: Σ Γ(Q_i) / Σ |Q_i|(|Q_i|−1); 0 when every class is a singleton.
/// \throws InvalidInput as `in_class_difference`
[[nodiscard]] double mean_in_class_difference(const Eigen::MatrixXd& difference, const std::vector<int>& assignment);

/// Printable name of a search ("automatic", "branch_and_bound", "uniform_cost", "branch_and_price").
[[nodiscard]] const char* to_string(ClusteringSearch search);

}  // namespace tipforge
