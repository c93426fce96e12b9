// Branch-and-price and the automatic search against brute force and against the depth-first
// branch-and-bound (the regression guard: the same optimum wherever the older search proves one).

#include <gtest/gtest.h>

#include <string>

#include "cluster_test_support.hpp"

namespace tipforge {
namespace {

TEST(BranchAndPrice, MatchesBruteForce) {
  for (int n = 2; n <= 10; ++n) {
    for (int seed = 0; seed < 3; ++seed) {
      const Eigen::MatrixXd d =
          seed == 2 ? structured_matrix(n, 3, 300 + static_cast<std::uint64_t>(n))
                    : random_matrix(n, 5000 * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(seed));
      const std::vector<double> best = brute_force(d);
      for (int k = 1; k <= std::min(5, n); ++k) {
        SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed) + " k=" + std::to_string(k));
        for (ClusteringSearch search : {ClusteringSearch::branch_and_price, ClusteringSearch::automatic}) {
          SCOPED_TRACE(to_string(search));
          const ClusteringResult r = cluster_areas(d, k, with_search(search));
          expect_valid(d, r, k);
          EXPECT_TRUE(r.optimal) << r.stop_reason;
          EXPECT_TRUE(near_relative(r.objective, best[static_cast<std::size_t>(k)], 1e-9))
              << r.objective << " vs brute force " << best[static_cast<std::size_t>(k)];
          if (k == 1 || k == n) {
            EXPECT_EQ(r.method, "trivial");
          }
        }
      }
    }
  }
}

// Synthetic seeded instances the depth-first search proves within its node limit: branch-and-price
// must prove the same optimum. Covers planted groups from separated to overlapping and unstructured
// matrices, where the set-partitioning LP is fractional and Ryan–Foster branching has to close it.
TEST(BranchAndPrice, MatchesBranchAndBoundOnSyntheticInstances) {
  struct Case {
    int n, groups;
    double spread;  // < 0: uniform random matrix
    int k;
  };
  const std::vector<Case> cases = {{20, 4, 1.0, 4},  {22, 4, 3.0, 4},  {24, 5, 5.0, 5},
                                   {20, 3, 6.0, 3},  {18, 0, -1.0, 3}, {16, 0, -1.0, 4},
                                   {18, 0, -1.0, 6}, {24, 6, 2.0, 6},  {22, 3, 4.0, 2}};
  for (const Case& c : cases) {
    SCOPED_TRACE("n=" + std::to_string(c.n) + " k=" + std::to_string(c.k) + " spread=" + std::to_string(c.spread));
    const Eigen::MatrixXd d = c.spread > 0.0
                                  ? structured_matrix(c.n, c.groups, 40 + static_cast<std::uint64_t>(c.n), c.spread)
                                  : random_matrix(c.n, 400 + static_cast<std::uint64_t>(c.n));
    ClusteringOptions dfs = with_search(ClusteringSearch::branch_and_bound);
    dfs.node_limit = 20'000'000;
    const ClusteringResult reference = cluster_areas(d, c.k, dfs);
    ASSERT_TRUE(reference.optimal) << "the reference search must prove this case";
    ClusteringOptions bp = with_search(ClusteringSearch::branch_and_price);
    bp.sdp_bound = false;  // the semidefinite bound proves some of these alone (sdp_bound_test.cpp)
    const ClusteringResult r = cluster_areas(d, c.k, bp);
    expect_valid(d, r, c.k);
    EXPECT_TRUE(r.optimal) << r.stop_reason << ", gap " << r.gap;
    EXPECT_EQ(r.method, "branch_and_price");
    EXPECT_GE(r.bp_nodes, 1);
    EXPECT_GE(r.columns, c.k);
    EXPECT_LE(r.root_lower_bound, r.objective * (1.0 + 1e-9));
    EXPECT_TRUE(near_relative(r.objective, reference.objective, 1e-9)) << r.objective << " vs " << reference.objective;
  }
}

// The real 30-area instance: every K = 1 … 6 proven; K = 3, 4, 5 equal the optima the depth-first
// search proves (K = 5 in 7 s, so its value is the one it proved: docs/benchmarks.md).
TEST(BranchAndPrice, ProvesEveryKOnTheRealThirtyAreaInstance) {
  const Eigen::MatrixXd d = real30_matrix();
  ClusteringOptions dfs = with_search(ClusteringSearch::branch_and_bound);
  dfs.node_limit = 5'000'000;
  const ClusteringResult k3 = cluster_areas(d, 3, dfs);
  ASSERT_TRUE(k3.optimal);
  const std::vector<double> proven_by_dfs = {0.0, 0.0, k3.objective, 423.0860100498104, 274.61217251929315, 0.0};
  double previous = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 6; ++k) {
    SCOPED_TRACE("k=" + std::to_string(k));
    const ClusteringResult r = cluster_areas(d, k, with_search(ClusteringSearch::branch_and_price));
    expect_valid(d, r, k);
    ASSERT_TRUE(r.optimal) << r.stop_reason << ", gap " << r.gap;
    EXPECT_LE(r.objective, previous);
    previous = r.objective;
    const double expected = proven_by_dfs[static_cast<std::size_t>(k) - 1];
    if (expected > 0.0) {
      EXPECT_TRUE(near_relative(r.objective, expected, 1e-9)) << r.objective << " vs " << expected;
    }
  }
}

/// `changed` gives the brute-force optima on small instances (structured ones from `structured_seed`,
/// unstructured ones, whose LP is fractional so branching runs, from `random_seed`) and the same
/// optima as `reference` on the real 30 areas, where its column generation differs somewhere.
void expect_same_optima(const ClusteringOptions& changed, const ClusteringOptions& reference,
                        std::uint64_t structured_seed, std::uint64_t random_seed) {
  for (int n = 6; n <= 10; ++n) {
    for (int seed = 0; seed < 2; ++seed) {
      const Eigen::MatrixXd d = seed == 1
                                    ? structured_matrix(n, 3, structured_seed + static_cast<std::uint64_t>(n), 3.0)
                                    : random_matrix(n, random_seed + static_cast<std::uint64_t>(n));
      const std::vector<double> best = brute_force(d);
      for (int k = 2; k <= 4; ++k) {
        SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed) + " k=" + std::to_string(k));
        const ClusteringResult r = cluster_areas(d, k, changed);
        expect_valid(d, r, k);
        EXPECT_TRUE(r.optimal) << r.stop_reason;
        EXPECT_TRUE(near_relative(r.objective, best[static_cast<std::size_t>(k)], 1e-9))
            << r.objective << " vs brute force " << best[static_cast<std::size_t>(k)];
      }
    }
  }
  const Eigen::MatrixXd d = real30_matrix();
  bool differs = false;
  for (int k = 2; k <= 6; ++k) {
    SCOPED_TRACE("real30 k=" + std::to_string(k));
    const ClusteringResult a = cluster_areas(d, k, changed);
    const ClusteringResult b = cluster_areas(d, k, reference);
    expect_valid(d, a, k);
    ASSERT_TRUE(a.optimal && b.optimal);
    EXPECT_TRUE(near_relative(a.objective, b.objective, 1e-9)) << a.objective << " vs " << b.objective;
    differs = differs || a.columns != b.columns || a.nodes_expanded != b.nodes_expanded;
  }
  EXPECT_TRUE(differs) << "the option should change the column generation";
}

// Central (stabilised) pricing duals from the first round: brute-force optima on small instances,
// including unstructured ones whose LP is fractional (branching, so central duals at child nodes
// with artificials in the master), and the optima without stabilisation on the real 30 areas.
TEST(BranchAndPrice, CentralDualsGiveTheSameOptima) {
  ClusteringOptions central = with_search(ClusteringSearch::branch_and_price);
  central.stabilise_after_nodes = 0;
  ClusteringOptions vertex = central;
  vertex.stabilise_after_nodes = -1;
  expect_same_optima(central, vertex, 700, 900);
}

// In-out smoothing of the central duals (ClusteringOptions::dual_smoothing): brute-force optima on
// small instances (fractional LPs and branching included) and the unsmoothed optima on the real 30
// areas, whose column generation it changes.
TEST(BranchAndPrice, SmoothedDualsGiveTheSameOptima) {
  ClusteringOptions smoothed = with_search(ClusteringSearch::branch_and_price);
  smoothed.stabilise_after_nodes = 0;
  smoothed.dual_smoothing = 0.5;
  ClusteringOptions centre = smoothed;
  centre.dual_smoothing = 0.0;
  expect_same_optima(smoothed, centre, 800, 1900);
}

TEST(BranchAndPrice, NodeAndTimeLimitsReturnABoundedIncumbent) {
  // Limits that stop an exact pricing search part way (its bound then comes from the parts left).
  const Eigen::MatrixXd small = random_matrix(10, 17);
  const std::vector<double> best = brute_force(small);
  for (int k : {2, 3, 4}) {
    for (std::int64_t limit : {1, 5, 50, 200, 1000}) {
      SCOPED_TRACE("k=" + std::to_string(k) + " limit=" + std::to_string(limit));
      ClusteringOptions o = with_search(ClusteringSearch::branch_and_price);
      o.node_limit = limit;
      o.stabilise_after_nodes = limit % 2 == 0 ? 0 : -1;
      const ClusteringResult r = cluster_areas(small, k, o);
      expect_valid(small, r, k);
      EXPECT_LE(r.lower_bound, best[static_cast<std::size_t>(k)] * (1 + 1e-9));
      EXPECT_GE(r.objective, best[static_cast<std::size_t>(k)] * (1 - 1e-12));
      if (!r.optimal) {
        EXPECT_EQ(r.stop_reason, "node limit");
      }
    }
  }
  const Eigen::MatrixXd d = random_matrix(40, 3);
  ClusteringOptions o = with_search(ClusteringSearch::branch_and_price);
  o.node_limit = 200;
  const ClusteringResult r = cluster_areas(d, 5, o);
  expect_valid(d, r, 5);
  EXPECT_FALSE(r.optimal);
  EXPECT_EQ(r.stop_reason, "node limit");
  EXPECT_GT(r.gap, 0.0);
  EXPECT_LE(r.nodes_expanded, 200);
  o.node_limit = 0;
  o.time_limit_s = 1e-6;
  const ClusteringResult t = cluster_areas(d, 5, o);
  expect_valid(d, t, 5);
  EXPECT_FALSE(t.optimal);
  EXPECT_EQ(t.stop_reason, "time limit");
}

TEST(BranchAndPrice, AutomaticHandsOverWhenTheDepthFirstBudgetRunsOut) {
  const Eigen::MatrixXd d = real30_matrix();
  ClusteringOptions o = with_search(ClusteringSearch::automatic);
  o.dfs_node_budget = 1000;
  const ClusteringResult r = cluster_areas(d, 4, o);
  EXPECT_TRUE(r.optimal);
  EXPECT_EQ(r.method, "branch_and_price");
  EXPECT_TRUE(near_relative(r.objective, 423.0860100498104, 1e-9));
  EXPECT_GE(r.nodes_expanded, 1000);
  const ClusteringResult small =
      cluster_areas(structured_matrix(12, 3, 12), 3, with_search(ClusteringSearch::automatic));
  EXPECT_TRUE(small.optimal);
  EXPECT_EQ(small.method, "branch_and_bound");
  EXPECT_EQ(small.bp_nodes, 0);
}

TEST(BranchAndPrice, IsDeterministic) {
  const Eigen::MatrixXd d = structured_matrix(26, 4, 9, 4.0);
  ClusteringOptions o = with_search(ClusteringSearch::branch_and_price);
  const ClusteringResult a = cluster_areas(d, 5, o);
  const ClusteringResult b = cluster_areas(d, 5, o);
  EXPECT_EQ(a.assignment, b.assignment);
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  EXPECT_EQ(a.nodes_expanded, b.nodes_expanded);
  EXPECT_EQ(a.columns, b.columns);
}

TEST(ClusterAllK, ThreadCountDoesNotChangeResults) {
  const Eigen::MatrixXd d = structured_matrix(26, 4, 21, 3.0);
  ClusteringOptions one = with_search(ClusteringSearch::automatic);
  one.threads = 1;
  one.dfs_node_budget = 2000;  // hand most K over to branch-and-price (GLPK in two threads at once)
  ClusteringOptions two = one;
  two.threads = 2;
  const ClusteringSweep a = cluster_all_k(d, 6, one);
  const ClusteringSweep b = cluster_all_k(d, 6, two);
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    SCOPED_TRACE("k=" + std::to_string(i + 1));
    EXPECT_EQ(a.results[i].assignment, b.results[i].assignment);
    EXPECT_EQ(a.results[i].objective, b.results[i].objective);
    EXPECT_EQ(a.results[i].lower_bound, b.results[i].lower_bound);
    EXPECT_EQ(a.results[i].nodes_expanded, b.results[i].nodes_expanded);
    EXPECT_EQ(a.results[i].method, b.results[i].method);
    EXPECT_TRUE(b.results[i].optimal);
  }
  EXPECT_EQ(a.w, b.w);
}

}  // namespace
}  // namespace tipforge
