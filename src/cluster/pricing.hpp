#pragma once
// Pricing problem of the set-partitioning column generation (column_generation.cpp): find a class
// S of most negative reduced cost, i.e. of largest
//   g(S) = Σ_{G ∈ S} w_G − Σ_{G < H ∈ S} P(G, H)
// over "groups" G (areas a branch keeps together, contracted into one item): w_G = Σ_{i ∈ G} π_i
// minus the pairs inside G, P(G, H) = Σ_{i ∈ G, j ∈ H} S(i, j) ≥ 0, and conflicting groups (a branch
// keeps them apart) never both in S. With P ≥ 0, g is submodular: the marginal value of a group only
// falls as S grows, which both searches below rely on.

#include <cstdint>
#include <vector>

#include "cluster_internal.hpp"

namespace tipforge::cluster_detail {

/// One pricing instance (groups indexed 0 … n−1).
struct PricingProblem {
  int n = 0;
  std::vector<double> weight;             ///< w_G
  std::vector<double> pair;               ///< P, n×n row-major, zero diagonal
  std::vector<char> conflict;             ///< n×n row-major, 1 = never together
  std::vector<std::vector<int>> by_cost;  ///< per row, the other groups in increasing P

  [[nodiscard]] double p(int a, int b) const {
    return pair[static_cast<std::size_t>(a) * static_cast<std::size_t>(n) + static_cast<std::size_t>(b)];
  }
  [[nodiscard]] bool conflicts(int a, int b) const {
    return conflict[static_cast<std::size_t>(a) * static_cast<std::size_t>(n) + static_cast<std::size_t>(b)] != 0;
  }
  /// Fills `by_cost` from `pair`.
  void sort_rows();
};

/// Classes found by a pricing search and what it proved.
struct PricingResult {
  std::vector<std::vector<int>> sets;  ///< groups of each class found with g > threshold
  std::vector<double> values;          ///< g of each
  /// Proven upper bound on max g over all classes (exact search only; the threshold when nothing
  /// better exists).
  double upper_bound = 0.0;
  bool complete = false;  ///< the exact search ran to the end (upper_bound is max(best, threshold))
};

/// Local search (add, drop, then swap while one improves) from each start set and from every group
/// alone, keeping up to `max_sets` distinct classes of largest g above `threshold`.
PricingResult price_heuristic(const PricingProblem& problem, double threshold, int max_sets,
                              const std::vector<std::vector<int>>& starts);

/// Exact depth-first branch-and-bound on max g, counting its nodes in `budget`. Only classes with
/// g > threshold are reported; upper_bound is max(threshold, best g) when complete, else the largest
/// bound of the parts the budget cut off.
PricingResult price_exact(const PricingProblem& problem, double threshold, int max_sets, Budget& budget);

}  // namespace tipforge::cluster_detail
