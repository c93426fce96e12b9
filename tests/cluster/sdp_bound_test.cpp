// The semidefinite K-partition bound (src/cluster/sdp_bound.hpp): never above the optimum (brute
// force on small instances, the proven optimum on the real 30 areas) for K = 2 … 4, tightened by
// its cuts, certified whatever csdp returns, reported as `method` "sdp" by the automatic search,
// and a proof with the same optimum as the depth-first search where it reaches the incumbent.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cluster_test_support.hpp"
#include "sdp_bound.hpp"
#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

using cluster_detail::partition_sdp_bound;
using cluster_detail::SdpBoundLimits;

// The symmetric part with a zero diagonal, as the searches see it.
Eigen::MatrixXd symmetric(const Eigen::MatrixXd& d) {
  Eigen::MatrixXd s = 0.5 * (d + d.transpose());
  s.diagonal().setZero();
  return s;
}

#define SKIP_WITHOUT_CSDP()                                     \
  if (cluster_detail::find_csdp().empty()) {                    \
    GTEST_SKIP() << "csdp (Debian coinor-csdp) is not on PATH"; \
  }

TEST(SdpBound, NeverAboveTheBruteForceOptimum) {
  SKIP_WITHOUT_CSDP();
  for (int n = 3; n <= 10; ++n) {
    for (int seed = 0; seed < 3; ++seed) {
      const Eigen::MatrixXd d = seed == 2 ? structured_matrix(n, 2, 700 + static_cast<std::uint64_t>(n))
                                          : random_matrix(n, 9100 * static_cast<std::uint64_t>(n) + seed);
      SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed));
      const double optimum_half = 0.5 * brute_force(d)[2];
      SdpBoundLimits limits;
      limits.time_limit_s = 0.0;
      const auto r = partition_sdp_bound(symmetric(d), 2, limits);
      ASSERT_TRUE(r.ran) << r.note;
      EXPECT_LE(r.half_lower_bound, optimum_half * (1.0 + 1e-9) + 1e-9);
      // Two planted groups: the relaxation is close to exact.
      if (seed == 2) {
        EXPECT_GE(r.half_lower_bound, 0.95 * optimum_half);
      }
    }
  }
}

// K ≥ 3 (pair and clique cuts besides the triangles), with every round the default allows.
TEST(SdpBound, NeverAboveTheBruteForceOptimumForMoreClasses) {
  SKIP_WITHOUT_CSDP();
  for (int n = 5; n <= 9; ++n) {
    for (int seed = 0; seed < 2; ++seed) {
      const Eigen::MatrixXd d = seed == 1 ? structured_matrix(n, 3, 800 + static_cast<std::uint64_t>(n))
                                          : random_matrix(n, 9300 * static_cast<std::uint64_t>(n) + seed);
      const std::vector<double> best = brute_force(d);
      for (int k = 3; k <= 4 && k < n; ++k) {
        SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed) + " k=" + std::to_string(k));
        SdpBoundLimits limits;
        limits.rounds = 10;
        limits.time_limit_s = 0.0;
        const auto r = partition_sdp_bound(symmetric(d), k, limits);
        ASSERT_TRUE(r.ran) << r.note;
        const double optimum_half = 0.5 * best[static_cast<std::size_t>(k)];
        EXPECT_LE(r.half_lower_bound, optimum_half * (1.0 + 1e-9) + 1e-9);
        EXPECT_GE(r.half_lower_bound, seed == 1 && k == 3 ? 0.95 * optimum_half : -1e-9);
      }
    }
  }
}

// The first solve has no cut; pair and clique cuts lift the bound for K = 3, 4 on real areas and
// keep it below the proven optimum.
TEST(SdpBound, CutsTightenTheBoundForMoreClasses) {
  SKIP_WITHOUT_CSDP();
  const Eigen::MatrixXd d = real30_matrix();
  for (int k = 3; k <= 4; ++k) {
    SCOPED_TRACE("k=" + std::to_string(k));
    const ClusteringResult exact = cluster_areas(d, k, with_search(ClusteringSearch::branch_and_price));
    ASSERT_TRUE(exact.optimal);
    SdpBoundLimits plain;
    plain.rounds = 1;
    plain.time_limit_s = 0.0;
    SdpBoundLimits cut = plain;
    cut.rounds = 4;
    const auto r1 = partition_sdp_bound(symmetric(d), k, plain);
    const auto r4 = partition_sdp_bound(symmetric(d), k, cut);
    ASSERT_TRUE(r1.ran && r4.ran) << r1.note << r4.note;
    EXPECT_EQ(r1.cuts, 0);
    EXPECT_GT(r4.cuts, 0);
    EXPECT_GT(r4.half_lower_bound, r1.half_lower_bound + 0.05 * exact.objective);
    EXPECT_LE(2.0 * r4.half_lower_bound, exact.objective * (1.0 + 1e-9));
  }
}

TEST(SdpBound, CutsTightenTheBoundOnRealAreas) {
  SKIP_WITHOUT_CSDP();
  const Eigen::MatrixXd d = real30_matrix();
  const ClusteringResult exact = cluster_areas(d, 2, with_search(ClusteringSearch::branch_and_bound));
  ASSERT_TRUE(exact.optimal);
  SdpBoundLimits plain;
  plain.rounds = 1;
  plain.time_limit_s = 0.0;
  SdpBoundLimits cut = plain;
  cut.rounds = 3;
  const auto r1 = partition_sdp_bound(symmetric(d), 2, plain);
  const auto r3 = partition_sdp_bound(symmetric(d), 2, cut);
  ASSERT_TRUE(r1.ran && r3.ran) << r1.note << r3.note;
  EXPECT_EQ(r1.cuts, 0);
  EXPECT_GT(r3.cuts, 0);
  EXPECT_GT(r3.half_lower_bound, r1.half_lower_bound + 1e-3 * exact.objective);
  EXPECT_LE(2.0 * r3.half_lower_bound, exact.objective * (1.0 + 1e-9));
  EXPECT_GE(2.0 * r3.half_lower_bound, 0.97 * exact.objective);
}

// A `csdp` that ignores the problem and writes an arbitrary dual vector: the certified bound must
// still hold, because it is recomputed from the vector alone.
TEST(SdpBound, CertifiedWhateverCsdpReturns) {
  SKIP_WITHOUT_CSDP();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tipforge-fake-csdp";
  std::filesystem::create_directories(dir);
  {
    std::ofstream script(dir / "csdp");
    script << "#!/bin/sh\nm=$(head -n 1 \"$1\")\ni=0\nwhile [ $i -lt $m ]; do printf '%d ' $(( (i % 7) * -100 + 3 ));"
              " i=$((i+1)); done > \"$2\"\necho >> \"$2\"\n";
  }
  std::filesystem::permissions(dir / "csdp", std::filesystem::perms::owner_all);
  const std::string old_path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  setenv("PATH", (dir.string() + ":" + old_path).c_str(), 1);
  const Eigen::MatrixXd d = structured_matrix(9, 2, 77);
  SdpBoundLimits limits;
  limits.time_limit_s = 0.0;
  const auto r = partition_sdp_bound(symmetric(d), 2, limits);
  setenv("PATH", old_path.c_str(), 1);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(r.ran) << r.note;
  EXPECT_LE(r.half_lower_bound, 0.5 * brute_force(d)[2] * (1.0 + 1e-9));
}

TEST(SdpBound, AutomaticSearchReportsTheSdpBound) {
  SKIP_WITHOUT_CSDP();
  const Eigen::MatrixXd d = real30_matrix();
  const ClusteringResult exact = cluster_areas(d, 2, with_search(ClusteringSearch::branch_and_bound));
  // A node limit far too small for the searches, so the semidefinite bound is the best one.
  ClusteringOptions o = with_search(ClusteringSearch::automatic);
  o.node_limit = 2;
  const ClusteringResult r = cluster_areas(d, 2, o);
  expect_valid(d, r, 2);
  EXPECT_EQ(r.method, "sdp");
  EXPECT_FALSE(r.optimal);
  EXPECT_LE(r.lower_bound, exact.objective * (1.0 + 1e-9));
  EXPECT_GE(r.lower_bound, 0.97 * exact.objective);
  o.sdp_bound = false;
  const ClusteringResult without = cluster_areas(d, 2, o);
  EXPECT_NE(without.method, "sdp");
  EXPECT_LT(without.lower_bound, r.lower_bound);
}

// A gap goal the semidefinite bound meets: branch-and-price is skipped, the K is not called proven,
// and a goal outside [0, 1) is refused.
TEST(SdpBound, GapGoalSkipsBranchAndPrice) {
  SKIP_WITHOUT_CSDP();
  const Eigen::MatrixXd d = real30_matrix();
  ClusteringOptions o = with_search(ClusteringSearch::automatic);
  o.node_limit = 2;
  o.relative_gap_goal = 0.05;
  const ClusteringResult r = cluster_areas(d, 2, o);
  expect_valid(d, r, 2);
  EXPECT_EQ(r.method, "sdp");
  EXPECT_EQ(r.stop_reason, "gap goal");
  EXPECT_FALSE(r.optimal);
  EXPECT_EQ(r.columns, 0);
  EXPECT_LE(r.relative_gap, 0.05);
  o.relative_gap_goal = 0.0;
  const ClusteringResult full = cluster_areas(d, 2, o);
  EXPECT_GT(full.columns, 0);  // without the goal branch-and-price runs after the bound
  o.relative_gap_goal = 1.5;
  EXPECT_THROW((void)cluster_areas(d, 2, o), InvalidInput);
}

// Three planted groups of 8 areas (N = 8 K): the relaxation reaches the incumbent, proves it
// without branch-and-price, and the optimum is the depth-first search's.
TEST(SdpBound, ProvesThePlantedOptimumForThreeClasses) {
  SKIP_WITHOUT_CSDP();
  const Eigen::MatrixXd d = structured_matrix(24, 3, 2403, 1.5);
  const ClusteringResult exact = cluster_areas(d, 3, with_search(ClusteringSearch::branch_and_bound));
  ASSERT_TRUE(exact.optimal);
  ClusteringOptions o = with_search(ClusteringSearch::automatic);
  o.dfs_node_budget = o.dfs_node_budget_large_classes = 1;  // leave the proof to the bound
  o.sdp_areas_per_class = 8;
  const ClusteringResult r = cluster_areas(d, 3, o);
  expect_valid(d, r, 3);
  EXPECT_EQ(r.method, "sdp");
  EXPECT_TRUE(r.optimal);
  EXPECT_EQ(r.columns, 0);  // branch-and-price did not run
  EXPECT_NEAR(r.objective, exact.objective, 1e-9 * exact.objective);
  o.sdp_areas_per_class = 9;  // 24 < 9 · 3: branch-and-price proves it instead
  const ClusteringResult priced = cluster_areas(d, 3, o);
  EXPECT_EQ(priced.method, "branch_and_price");
  EXPECT_TRUE(priced.optimal);
  EXPECT_NEAR(priced.objective, exact.objective, 1e-9 * exact.objective);
}

}  // namespace
}  // namespace tipforge
