#include "tipforge/cluster/clustering.hpp"
#include "tipforge/cluster/elbow.hpp"

#include "expect_error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "cluster_test_support.hpp"
#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

TEST(InClassDifference, CountsOrderedPairs) {
  Eigen::MatrixXd d(3, 3);
  d << 0, 1, 4, 1, 0, 2, 4, 2, 0;
  EXPECT_DOUBLE_EQ(in_class_difference(d, {0, 0, 0}), 2.0 * (1 + 4 + 2));
  EXPECT_DOUBLE_EQ(in_class_difference(d, {0, 0, 1}), 2.0);
  EXPECT_DOUBLE_EQ(mean_in_class_difference(d, {0, 0, 0}), 14.0 / 6.0);
  EXPECT_DOUBLE_EQ(mean_in_class_difference(d, {0, 1, 0}), 8.0 / 2.0);
  EXPECT_DOUBLE_EQ(mean_in_class_difference(d, {0, 1, 2}), 0.0);  // singletons only
  EXPECT_THROW_NAMING((void)in_class_difference(d, {0, 0}), InvalidInput, "assignment has 2 entries", "N = 3");
  EXPECT_THROW_NAMING((void)in_class_difference(d, {0, -1, 0}), InvalidInput, "assignment[1] is -1");
}

TEST(ClusterAreas, BothSearchesMatchBruteForce) {
  for (int n = 1; n <= 10; ++n) {
    const int seeds = n <= 5 ? 2 : 3;
    for (int seed = 0; seed < seeds; ++seed) {
      const Eigen::MatrixXd d =
          (seed % 3 == 2) ? structured_matrix(n, 3, 100 + static_cast<std::uint64_t>(n))
                          : random_matrix(n, 1000 * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(seed));
      const std::vector<double> best = brute_force(d);
      for (int k = 1; k <= std::min(4, n); ++k) {
        SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed) + " k=" + std::to_string(k));
        for (ClusteringSearch search : {ClusteringSearch::branch_and_bound, ClusteringSearch::uniform_cost}) {
          SCOPED_TRACE(to_string(search));
          const ClusteringResult r = cluster_areas(d, k, with_search(search));
          expect_valid(d, r, k);
          EXPECT_TRUE(r.optimal);
          EXPECT_TRUE(near_relative(r.objective, best[static_cast<std::size_t>(k)], 1e-9))
              << r.objective << " vs brute force " << best[static_cast<std::size_t>(k)];
        }
      }
    }
  }
}

TEST(ClusterAreas, FastSearchMatchesUniformCostOnLargerInputs) {
  struct Case {
    int n, groups, k;
    double spread;  // < 0: unstructured uniform random matrix
  };
  const std::vector<Case> cases = {{12, 3, 3, 1.0},  {13, 3, 2, 1.0},  {14, 4, 4, 1.0}, {15, 3, 3, 2.0},
                                   {16, 4, 4, 1.0},  {16, 4, 4, 2.5},  {16, 3, 5, 1.0}, {12, 0, 2, -1.0},
                                   {16, 0, 2, -1.0}, {15, 0, 3, -1.0}, {14, 0, 4, -1.0}};
  for (const Case& c : cases) {
    const bool structured = c.spread > 0.0;
    SCOPED_TRACE("n=" + std::to_string(c.n) + " k=" + std::to_string(c.k) + (structured ? " structured" : " random"));
    const Eigen::MatrixXd d = structured
                                  ? structured_matrix(c.n, c.groups, 7 + static_cast<std::uint64_t>(c.n), c.spread)
                                  : random_matrix(c.n, 77 + static_cast<std::uint64_t>(c.n));
    const ClusteringResult fast = cluster_areas(d, c.k, with_search(ClusteringSearch::branch_and_bound));
    const ClusteringResult ucs = cluster_areas(d, c.k, with_search(ClusteringSearch::uniform_cost));
    expect_valid(d, fast, c.k);
    expect_valid(d, ucs, c.k);
    ASSERT_TRUE(fast.optimal);
    ASSERT_TRUE(ucs.optimal) << ucs.stop_reason;
    EXPECT_TRUE(near_relative(fast.objective, ucs.objective, 1e-9)) << fast.objective << " vs " << ucs.objective;
  }
}

TEST(ClusterAreas, RecoversPlantedGroups) {
  const Eigen::MatrixXd d = structured_matrix(24, 4, 5, 0.5, 0.1);
  const ClusteringResult r = cluster_areas(d, 4);
  expect_valid(d, r, 4);
  EXPECT_TRUE(r.optimal);
  for (int m : r.class_sizes) EXPECT_EQ(m, 6);
  // Areas in the same class are closer to each other than to any area of another class.
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j)
      for (int l = 0; l < 24; ++l)
        if (r.assignment[static_cast<std::size_t>(i)] == r.assignment[static_cast<std::size_t>(j)] &&
            r.assignment[static_cast<std::size_t>(i)] != r.assignment[static_cast<std::size_t>(l)]) {
          EXPECT_LT(d(i, j), d(i, l));
        }
}

TEST(ClusterAreas, PermutingTheInputKeepsTheOptimum) {
  const Eigen::MatrixXd d = random_matrix(11, 42);
  std::vector<int> perm(11);
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(3);
  std::shuffle(perm.begin(), perm.end(), rng);
  Eigen::MatrixXd q(11, 11);
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) q(i, j) = d(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]);
  for (int k = 1; k <= 5; ++k) {
    const ClusteringResult a = cluster_areas(d, k, with_search(ClusteringSearch::branch_and_bound));
    const ClusteringResult b = cluster_areas(q, k, with_search(ClusteringSearch::branch_and_bound));
    EXPECT_TRUE(a.optimal && b.optimal);
    EXPECT_TRUE(near_relative(a.objective, b.objective, 1e-9));
  }
}

// The real 30-area instance of the benchmark (contact areas of automatic grasps on training shapes
// and YCB objects); the node limit bounds the test's run time should the search regress.
TEST(ClusterAreas, ProvesTheRealThirtyAreaInstanceOptimal) {
  static const double upper[] = {
#include "../bench/cluster/real30_upper.inc"
  };
  constexpr int n = 30;
  ASSERT_EQ(sizeof(upper) / sizeof(upper[0]), static_cast<std::size_t>(n * (n - 1) / 2));
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  std::size_t at = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) d(i, j) = d(j, i) = upper[at++];
  ClusteringOptions o = with_search(ClusteringSearch::branch_and_bound);
  o.node_limit = 30'000'000;
  const ClusteringResult r = cluster_areas(d, 4, o);
  expect_valid(d, r, 4);
  ASSERT_TRUE(r.optimal) << r.stop_reason << ", lower bound " << r.lower_bound;
  EXPECT_LE(r.objective, r.initial_upper_bound * (1.0 + 1e-12));
  // Best value found by both searches (and by k-medoids + local search) before the bound proved it.
  EXPECT_TRUE(near_relative(r.objective, 423.0860100498104, 1e-9)) << r.objective;
}

TEST(ClusterAreas, DegenerateMatrices) {
  for (ClusteringSearch search : {ClusteringSearch::branch_and_bound, ClusteringSearch::uniform_cost}) {
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(7, 7);  // identical areas
    for (int k = 1; k <= 7; ++k) {
      const ClusteringResult r = cluster_areas(zero, k, with_search(search));
      expect_valid(zero, r, k);
      EXPECT_TRUE(r.optimal);
      EXPECT_EQ(r.objective, 0.0);
      EXPECT_EQ(r.w, 0.0);
    }
    const Eigen::MatrixXd one = Eigen::MatrixXd::Zero(1, 1);
    const ClusteringResult r1 = cluster_areas(one, 1, with_search(search));
    EXPECT_EQ(r1.assignment, std::vector<int>{0});
    EXPECT_TRUE(r1.optimal);
    const Eigen::MatrixXd d = random_matrix(6, 9);
    const ClusteringResult all = cluster_areas(d, 6, with_search(search));  // K = N: singletons
    EXPECT_EQ(all.objective, 0.0);
    EXPECT_EQ(all.w, 0.0);
    EXPECT_TRUE(all.optimal);
  }
}

TEST(ClusterAreas, NodeLimitReturnsBoundedIncumbent) {
  const Eigen::MatrixXd d = random_matrix(18, 2024);
  for (ClusteringSearch search : {ClusteringSearch::branch_and_bound, ClusteringSearch::uniform_cost}) {
    SCOPED_TRACE(to_string(search));
    ClusteringOptions o = with_search(search);
    o.node_limit = 50;
    const ClusteringResult r = cluster_areas(d, 4, o);
    expect_valid(d, r, 4);
    EXPECT_FALSE(r.optimal);
    EXPECT_EQ(r.stop_reason, "node limit");
    EXPECT_LE(r.nodes_expanded, 50);
    EXPECT_LE(r.lower_bound, r.objective);
    EXPECT_GE(r.lower_bound, 0.0);
    EXPECT_GT(r.gap, 0.0);
    EXPECT_NEAR(r.gap, r.objective - r.lower_bound, 1e-12 * r.objective);
    EXPECT_GT(r.relative_gap, 0.0);
  }
  // The bound of a stopped search never exceeds the true optimum.
  const Eigen::MatrixXd small = random_matrix(10, 11);
  const double best = brute_force(small)[3];
  for (std::int64_t limit : {1, 10, 100, 1000}) {
    for (ClusteringSearch search : {ClusteringSearch::branch_and_bound, ClusteringSearch::uniform_cost}) {
      ClusteringOptions o = with_search(search);
      o.node_limit = limit;
      const ClusteringResult r = cluster_areas(small, 3, o);
      expect_valid(small, r, 3);
      EXPECT_LE(r.lower_bound, best * (1 + 1e-12));
      EXPECT_GE(r.objective, best * (1 - 1e-12));
    }
  }
}

TEST(ClusterAreas, TimeAndMemoryLimitsReturnBoundedIncumbent) {
  const Eigen::MatrixXd d = random_matrix(24, 5);
  ClusteringOptions o;
  o.time_limit_s = 1e-6;
  const ClusteringResult r = cluster_areas(d, 5, o);
  expect_valid(d, r, 5);
  EXPECT_FALSE(r.optimal);
  EXPECT_EQ(r.stop_reason, "time limit");

  ClusteringOptions m = with_search(ClusteringSearch::uniform_cost);
  m.max_stored_nodes = 1000;
  const ClusteringResult u = cluster_areas(d, 5, m);
  expect_valid(d, u, 5);
  EXPECT_FALSE(u.optimal);
  EXPECT_EQ(u.stop_reason, "memory limit");
  EXPECT_GT(u.initial_upper_bound, 0.0);
}

TEST(ClusterAreas, SeedIsReproducible) {
  const Eigen::MatrixXd d = random_matrix(20, 8);
  ClusteringOptions o = with_search(ClusteringSearch::branch_and_bound);
  o.node_limit = 2000;
  o.seed = 99;
  const ClusteringResult a = cluster_areas(d, 4, o);
  const ClusteringResult b = cluster_areas(d, 4, o);
  EXPECT_EQ(a.assignment, b.assignment);
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  EXPECT_EQ(a.nodes_expanded, b.nodes_expanded);
}

TEST(ClusterAllK, SweepsEveryK) {
  const Eigen::MatrixXd d = structured_matrix(10, 3, 31, 0.7, 0.2);
  const ClusteringSweep sweep = cluster_all_k(d, 6, with_search(ClusteringSearch::branch_and_bound));
  ASSERT_EQ(sweep.results.size(), 6u);
  ASSERT_EQ(sweep.w.size(), 6u);
  EXPECT_TRUE(sweep.all_optimal);
  const std::vector<double> best = brute_force(d);
  for (int k = 1; k <= 6; ++k) {
    const ClusteringResult& r = sweep.results[static_cast<std::size_t>(k) - 1];
    expect_valid(d, r, k);
    EXPECT_DOUBLE_EQ(sweep.w[static_cast<std::size_t>(k) - 1], r.w);
    EXPECT_TRUE(near_relative(r.objective, best[static_cast<std::size_t>(k)], 1e-9));
    if (k > 1) {
      EXPECT_LE(r.objective, sweep.results[static_cast<std::size_t>(k) - 2].objective * (1 + 1e-12));
    }
  }
  // Three planted groups: W drops sharply up to K = 3, and the elbow finds it.
  EXPECT_LT(sweep.w[2], 0.2 * sweep.w[1]);
  EXPECT_EQ(select_elbow_k(sweep.w).k, 3);
}

TEST(ClusterAreas, RejectsBadInput) {
  const Eigen::MatrixXd good = random_matrix(5, 1);
  const auto message = [](const auto& call) { return testing::error_message<InvalidInput>(call); };
  EXPECT_NE(message([&] { (void)cluster_areas(Eigen::MatrixXd(3, 4), 2); }).find("square"), std::string::npos);
  EXPECT_NE(message([&] { (void)cluster_areas(Eigen::MatrixXd(0, 0), 1); }).find("square"), std::string::npos);
  EXPECT_NE(message([&] { (void)cluster_areas(good, 0); }).find("K is 0"), std::string::npos);
  EXPECT_NE(message([&] { (void)cluster_areas(good, 6); }).find("N = 5"), std::string::npos);
  EXPECT_NE(message([&] { (void)cluster_all_k(good, 7); }).find("k_max"), std::string::npos);

  Eigen::MatrixXd nan = good;
  nan(1, 2) = nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { (void)cluster_areas(nan, 2); }).find("finite"), std::string::npos);
  Eigen::MatrixXd inf = good;
  inf(0, 4) = inf(4, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(message([&] { (void)cluster_areas(inf, 2); }).find("finite"), std::string::npos);
  Eigen::MatrixXd negative = good;
  negative(3, 1) = negative(1, 3) = -0.5;
  const std::string neg = message([&] { (void)cluster_areas(negative, 2); });
  EXPECT_NE(neg.find("non-negative"), std::string::npos);
  EXPECT_NE(neg.find("(1, 3)"), std::string::npos) << neg;
  Eigen::MatrixXd asym = good;
  asym(0, 1) += 0.1;
  const std::string as = message([&] { (void)cluster_areas(asym, 2); });
  EXPECT_NE(as.find("symmetric"), std::string::npos);
  EXPECT_NE(as.find("(0, 1)"), std::string::npos) << as;
  Eigen::MatrixXd diag = good;
  diag(2, 2) = 0.3;
  EXPECT_NE(message([&] { (void)cluster_areas(diag, 2); }).find("diagonal entry (2, 2)"), std::string::npos);

  // Tiny asymmetry within the tolerance is accepted; validation can be switched off.
  Eigen::MatrixXd slight = good;
  slight(0, 1) += 1e-12;
  EXPECT_NO_THROW((void)cluster_areas(slight, 2));
  ClusteringOptions off;
  off.validate_input = false;
  EXPECT_NO_THROW((void)cluster_areas(asym, 2, off));
  EXPECT_THROW_NAMING((void)cluster_areas(good, 0, off), InvalidInput, "K is 0",
                      "1 <= K <= N = 5");  // K is always checked
  ClusteringOptions bad_tol;
  bad_tol.tolerance = -1.0;
  EXPECT_THROW_NAMING((void)cluster_areas(good, 2, bad_tol), InvalidInput, "tolerance is -1");
}

}  // namespace
}  // namespace tipforge
