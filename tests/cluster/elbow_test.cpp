#include "tipforge/cluster/elbow.hpp"
#include "expect_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

TEST(Elbow, SharpKnee) {
  const ElbowResult r = select_elbow_k({10.0, 5.0, 1.0, 0.8, 0.6, 0.5});
  EXPECT_EQ(r.k, 3);
  EXPECT_EQ(r.reason, "elbow");
  ASSERT_EQ(r.distance.size(), 6u);
  EXPECT_EQ(r.distance.front(), 0.0);
  EXPECT_EQ(r.distance.back(), 0.0);
  for (double x : r.distance) EXPECT_LE(x, r.distance[2]);
}

TEST(Elbow, KneeOfAPiecewiseLinearCurve) {
  // Steep line down to K = 4, then nearly flat: the corner is the farthest point from the chord.
  std::vector<double> w;
  for (int k = 1; k <= 4; ++k) w.push_back(100.0 - 30.0 * (k - 1));
  for (int k = 5; k <= 9; ++k) w.push_back(10.0 - 1.0 * (k - 4));
  EXPECT_EQ(select_elbow_k(w).k, 4);
}

TEST(Elbow, HyperbolicCurve) {
  // W = 1/K² falls fastest at the start: its knee is at K = 2 on 1 … 8.
  std::vector<double> w;
  for (int k = 1; k <= 8; ++k) w.push_back(1.0 / (k * k));
  EXPECT_EQ(select_elbow_k(w).k, 2);
}

TEST(Elbow, ScaleAndOffsetInvariant) {
  const std::vector<double> w = {10.0, 5.0, 1.0, 0.8, 0.6, 0.5};
  std::vector<double> scaled;
  scaled.reserve(w.size());
  for (double x : w) scaled.push_back(1e-4 * x + 7.0);
  EXPECT_EQ(select_elbow_k(scaled).k, 3);
}

TEST(Elbow, EdgeCases) {
  EXPECT_EQ(select_elbow_k({3.0}).k, 1);
  EXPECT_EQ(select_elbow_k({3.0}).reason, "Kmax <= 2");
  EXPECT_EQ(select_elbow_k({3.0, 0.5}).k, 1);
  EXPECT_EQ(select_elbow_k({3.0, 0.5}).reason, "Kmax <= 2");
  const ElbowResult flat = select_elbow_k({2.0, 2.0, 2.0, 2.0});
  EXPECT_EQ(flat.k, 1);
  EXPECT_EQ(flat.reason, "flat curve");
  EXPECT_EQ(select_elbow_k({0.0, 0.0, 0.0}).reason, "flat curve");
  const ElbowResult line = select_elbow_k({4.0, 3.0, 2.0, 1.0, 0.0});
  EXPECT_EQ(line.k, 1);
  EXPECT_EQ(line.reason, "straight curve");
  // Two equally distant points: the smaller K wins.
  EXPECT_EQ(select_elbow_k({1.0, 0.0, 0.0, 1.0}).k, 2);
}

TEST(Elbow, RejectsBadInput) {
  EXPECT_THROW_NAMING((void)select_elbow_k(std::vector<double>{}), InvalidInput, "W(K) curve is empty");
  EXPECT_THROW_NAMING((void)select_elbow_k({1.0, std::numeric_limits<double>::quiet_NaN(), 0.0}), InvalidInput,
                      "W(2) is nan", "expected a finite value");
  EXPECT_THROW_NAMING((void)select_elbow_k({1.0, std::numeric_limits<double>::infinity(), 0.0}), InvalidInput,
                      "W(2) is inf");
  ElbowOptions o;
  o.flat_tolerance = -1.0;
  EXPECT_THROW_NAMING((void)select_elbow_k({1.0, 0.5, 0.2}, o), InvalidInput, "flat_tolerance");
}

// A sweep with W(K) = w[K−1] and the given proven flags.
ClusteringSweep sweep_of(const std::vector<double>& w, const std::vector<bool>& proven) {
  ClusteringSweep sweep;
  sweep.w = w;
  for (std::size_t i = 0; i < w.size(); ++i) {
    ClusteringResult r;
    r.k = static_cast<int>(i) + 1;
    r.w = w[i];
    r.optimal = proven[i];
    sweep.all_optimal = sweep.all_optimal && proven[i];
    sweep.results.push_back(r);
  }
  return sweep;
}

TEST(Elbow, SweepUsesOnlyProvenValues) {
  // With the unproven W(3) the elbow is K = 3; without it, K = 4.
  const std::vector<double> w = {10.0, 6.0, 2.0, 1.6, 1.4, 1.3};
  const std::vector<bool> flags = {true, true, false, true, true, true};
  const ElbowResult all = select_elbow_k(w);
  ASSERT_EQ(all.k, 3);
  const ElbowResult proven = select_elbow_k(sweep_of(w, flags));
  EXPECT_EQ(proven.k, 4);
  EXPECT_EQ(proven.left_out, std::vector<int>{3});
  EXPECT_TRUE(proven.unproven_used.empty());
  EXPECT_EQ(proven.distance[2], 0.0);
  EXPECT_NE(proven.reason.find("K = 3 not proven"), std::string::npos) << proven.reason;
  // Every K proven: the same choice as the plain curve.
  const ElbowResult same = select_elbow_k(sweep_of(w, std::vector<bool>(6, true)));
  EXPECT_EQ(same.k, all.k);
  EXPECT_EQ(same.reason, all.reason);
  EXPECT_EQ(same.distance, all.distance);
  // Told to use every value: the unproven one is used and named.
  ElbowOptions o;
  o.proven_only = false;
  const ElbowResult told = select_elbow_k(sweep_of(w, flags), o);
  EXPECT_EQ(told.k, 3);
  EXPECT_EQ(told.unproven_used, std::vector<int>{3});
}

TEST(Elbow, SweepSaysWhenTooFewValuesAreProven) {
  const std::vector<double> w = {10.0, 5.0, 1.0, 0.8, 0.6, 0.5};
  const ElbowResult r = select_elbow_k(sweep_of(w, {true, true, false, false, false, false}));
  EXPECT_EQ(r.k, select_elbow_k(w).k);
  EXPECT_EQ(r.unproven_used, (std::vector<int>{3, 4, 5, 6}));
  EXPECT_NE(r.reason.find("only K = 1, 2 proven"), std::string::npos) << r.reason;
  ClusteringSweep short_sweep = sweep_of(w, std::vector<bool>(6, true));
  short_sweep.results.pop_back();
  EXPECT_THROW_NAMING((void)select_elbow_k(short_sweep), InvalidInput, "fewer results than W(K) values");
}

}  // namespace
}  // namespace tipforge
