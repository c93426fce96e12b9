// The K = 2 semidefinite bound (src/cluster/sdp_bound.hpp): never above the optimum (brute force on
// small instances, the proven optimum on the real 30 areas), tightened by its triangle cuts,
// certified whatever csdp returns, and reported as `method` "sdp" by the automatic search.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cluster_test_support.hpp"
#include "sdp_bound.hpp"

namespace tipforge {
namespace {

using cluster_detail::SdpBoundLimits;
using cluster_detail::two_class_sdp_bound;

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
      const auto r = two_class_sdp_bound(symmetric(d), limits);
      ASSERT_TRUE(r.ran) << r.note;
      EXPECT_LE(r.half_lower_bound, optimum_half * (1.0 + 1e-9) + 1e-9);
      // Two planted groups: the relaxation is close to exact.
      if (seed == 2) {
        EXPECT_GE(r.half_lower_bound, 0.95 * optimum_half);
      }
    }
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
  const auto r1 = two_class_sdp_bound(symmetric(d), plain);
  const auto r3 = two_class_sdp_bound(symmetric(d), cut);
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
  const auto r = two_class_sdp_bound(symmetric(d), limits);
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

}  // namespace
}  // namespace tipforge
