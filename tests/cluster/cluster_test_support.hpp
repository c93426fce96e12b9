#pragma once
// Instances and checks shared by the clustering tests: seeded random and planted-group matrices,
// brute-force optima, structural checks of a result, and the real 30-area benchmark instance.

#include "tipforge/cluster/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace tipforge {

// Uniform random symmetric matrix, entries in [0, 1), zero diagonal.
inline Eigen::MatrixXd random_matrix(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) d(i, j) = d(j, i) = u(rng);
  return d;
}

// Areas drawn around `groups` centres in R³ (areas assigned to groups round-robin, then shuffled);
// difference = squared distance + uniform noise in [0, noise).
inline Eigen::MatrixXd structured_matrix(int n, int groups, std::uint64_t seed, double spread = 1.0,
                                         double noise = 0.5) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(static_cast<std::size_t>(groups));
  for (int c = 0; c < groups; ++c) centres.emplace_back(8.0 * g(rng), 8.0 * g(rng), 8.0 * g(rng));
  std::vector<int> label(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) label[static_cast<std::size_t>(i)] = i % groups;
  std::shuffle(label.begin(), label.end(), rng);
  std::vector<Eigen::Vector3d> x;
  x.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    x.push_back(centres[static_cast<std::size_t>(label[static_cast<std::size_t>(i)])] +
                spread * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      d(i, j) = d(j, i) =
          (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).squaredNorm() + noise * u(rng);
  return d;
}

// Optimal Σ Γ for every number of blocks 1 … N, by enumerating all set partitions as restricted
// growth strings. best[k] for k = 1 … N.
inline std::vector<double> brute_force(const Eigen::MatrixXd& d) {
  const int n = static_cast<int>(d.rows());
  std::vector<double> best(static_cast<std::size_t>(n) + 1, std::numeric_limits<double>::infinity());
  std::vector<int> a(static_cast<std::size_t>(n), 0);
  std::vector<int> prefix_max(static_cast<std::size_t>(n), 0);  // max of a[0..i]
  while (true) {
    double total = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j && a[static_cast<std::size_t>(i)] == a[static_cast<std::size_t>(j)]) total += d(i, j);
    const int blocks = prefix_max[static_cast<std::size_t>(n) - 1] + 1;
    best[static_cast<std::size_t>(blocks)] = std::min(best[static_cast<std::size_t>(blocks)], total);
    // Next restricted growth string: increment the last position that may grow.
    int i = n - 1;
    while (i > 0 && a[static_cast<std::size_t>(i)] > prefix_max[static_cast<std::size_t>(i) - 1]) --i;
    if (i == 0) break;
    ++a[static_cast<std::size_t>(i)];
    prefix_max[static_cast<std::size_t>(i)] =
        std::max(prefix_max[static_cast<std::size_t>(i) - 1], a[static_cast<std::size_t>(i)]);
    for (int j = i + 1; j < n; ++j) {
      a[static_cast<std::size_t>(j)] = 0;
      prefix_max[static_cast<std::size_t>(j)] = prefix_max[static_cast<std::size_t>(i)];
    }
  }
  return best;
}

inline bool near_relative(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max({1.0, std::abs(a), std::abs(b)});
}

// Structural checks every result must pass.
inline void expect_valid(const Eigen::MatrixXd& d, const ClusteringResult& r, int k) {
  ASSERT_EQ(r.assignment.size(), static_cast<std::size_t>(d.rows()));
  EXPECT_EQ(r.k, k);
  ASSERT_EQ(r.class_sizes.size(), static_cast<std::size_t>(k));
  int next = 0;
  for (int c : r.assignment) {
    ASSERT_GE(c, 0);
    ASSERT_LE(c, next) << "classes must be numbered in order of first appearance";
    if (c == next) ++next;
  }
  EXPECT_EQ(next, k);
  std::vector<int> sizes(static_cast<std::size_t>(k), 0);
  for (int c : r.assignment) ++sizes[static_cast<std::size_t>(c)];
  EXPECT_EQ(sizes, r.class_sizes);
  for (int m : r.class_sizes) EXPECT_GE(m, 1);
  EXPECT_TRUE(near_relative(r.objective, in_class_difference(d, r.assignment), 1e-12));
  EXPECT_TRUE(near_relative(r.w, mean_in_class_difference(d, r.assignment), 1e-12));
  EXPECT_LE(r.lower_bound, r.objective);
  EXPECT_GE(r.gap, 0.0);
  if (r.optimal) {
    EXPECT_EQ(r.stop_reason, "optimal");
    EXPECT_TRUE(near_relative(r.lower_bound, r.objective, 1e-9));
  }
}

inline ClusteringOptions with_search(ClusteringSearch search) {
  ClusteringOptions o;
  o.search = search;
  o.time_limit_s = 0.0;  // tests must not depend on the machine's speed
  return o;
}

// The real 30-area instance of the benchmark (tests/bench/cluster/real30_upper.inc).
inline Eigen::MatrixXd real30_matrix() {
  static const double upper[] = {
#include "../bench/cluster/real30_upper.inc"
  };
  constexpr int n = 30;
  static_assert(sizeof(upper) / sizeof(upper[0]) == n * (n - 1) / 2, "real30_upper.inc: expected 435 entries");
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  std::size_t at = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) d(i, j) = d(j, i) = upper[at++];
  return d;
}

}  // namespace tipforge
