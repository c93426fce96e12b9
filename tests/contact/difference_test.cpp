#include "tipforge/contact/difference.hpp"

#include "expect_error.hpp"
#include "tipforge/core/errors.hpp"

#include "area_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace tipforge {
namespace {

/// A synthetic area: `count` points on z = f(x, y) over the pad with noise, in F.
ContactArea synthetic_area(std::size_t count, double curvature, double tilt, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-7.5, 7.5);
  std::uniform_real_distribution<double> uy(-10.0, 10.0);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  ContactArea area;
  area.object = "synthetic";
  for (std::size_t i = 0; i < count; ++i) {
    const double x = ux(rng);
    const double y = uy(rng);
    area.points.emplace_back(x, y, curvature * x * x + tilt * y + noise(rng));
    area.normals.emplace_back(0, 0, -1);
  }
  return area;
}

/// Eq. 3 by brute force: the smaller set (ties: `i`), nearest by a linear scan, lowest index on ties.
double brute_force_gamma(const ContactArea& i, const ContactArea& j) {
  const ContactArea& from = j.size() < i.size() ? j : i;
  const ContactArea& to = j.size() < i.size() ? i : j;
  double sum = 0.0;
  for (const Eigen::Vector3d& p : from.points) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (std::size_t k = 0; k < to.size(); ++k) {
      const double d = (to.points[k] - p).squaredNorm();
      if (d < best) {
        best = d;
        best_index = k;
      }
    }
    const double dz = p.z() - to.points[best_index].z();
    sum += dz * dz;
  }
  return sum / static_cast<double>(from.size());
}

TEST(Difference, MatchesBruteForceNearestNeighbour) {
  const ContactArea a = synthetic_area(700, 0.05, 0.0, 1);
  const ContactArea b = synthetic_area(900, -0.02, 0.2, 2);
  const ContactArea c = synthetic_area(700, 0.0, 0.0, 3);
  for (const auto& [i, j] : {std::pair{&a, &b}, std::pair{&b, &a}, std::pair{&a, &c}, std::pair{&c, &b}}) {
    const double expected = brute_force_gamma(*i, *j);
    EXPECT_GT(expected, 0.0);
    EXPECT_NEAR(contact_difference(*i, *j), expected, 1e-12 * std::max(1.0, expected));
  }
}

/// Integer points in a small cube: many exact distance ties between points of different z, and
/// every squared z difference an integer, so γ is exact whatever the summation order.
ContactArea integer_area(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> coordinate(0, 6);
  ContactArea area;
  area.object = "integer";
  for (std::size_t i = 0; i < count; ++i) {
    area.points.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
    area.normals.emplace_back(0, 0, -1);
  }
  return area;
}

TEST(Difference, ExactWithTiesBrokenByLowestIndex) {
  // Several leaves each (more than 64 points), duplicates and ties everywhere.
  for (std::uint64_t seed = 40; seed < 46; ++seed) {
    const ContactArea a = integer_area(150 + 37 * (seed % 3), seed);
    const ContactArea b = integer_area(400, seed + 100);
    EXPECT_EQ(contact_difference(a, b), brute_force_gamma(a, b)) << "seed " << seed;
  }
  // The tie rule decides: (3, 0, 4) and (0, 5, 0) are both 5 from the origin.
  ContactArea query;
  query.points = {{0, 0, 0}};
  ContactArea target;
  target.points = {{3, 0, 4}, {0, 5, 0}};
  for (int i = 0; i < 200; ++i) target.points.emplace_back(50 + i, 50, 50);  // far away
  EXPECT_EQ(contact_difference(query, target), 16.0);
  std::swap(target.points[0], target.points[1]);
  EXPECT_EQ(contact_difference(query, target), 0.0);
}

TEST(Difference, PortableAndAutomaticSearchesAgreeToTheBit) {
  using contact_detail::AreaIndex;
  for (std::uint64_t seed = 50; seed < 54; ++seed) {
    const ContactArea a = synthetic_area(900, 0.04 * static_cast<double>(seed % 3), 0.1, seed);
    const ContactArea b = synthetic_area(1300, -0.03, 0.3 * static_cast<double>(seed % 2), seed + 7);
    const AreaIndex from(a.points);
    const AreaIndex to(b.points);
    EXPECT_EQ(from.sum_squared_z_difference(to, AreaIndex::InstructionSet::automatic),
              from.sum_squared_z_difference(to, AreaIndex::InstructionSet::portable));
  }
}

TEST(Difference, SelfDifferenceIsZero) {
  const ContactArea a = synthetic_area(500, 0.1, 0.3, 4);
  EXPECT_EQ(contact_difference(a, a), 0.0);
  const Eigen::MatrixXd d = difference_matrix({a, a});
  EXPECT_EQ(d(0, 1), 0.0);
  EXPECT_EQ(d(0, 0), 0.0);
}

TEST(Difference, SymmetricWithTheLowerIndexAsSmallerOnTies) {
  const ContactArea a = synthetic_area(600, 0.05, 0.0, 5);
  const ContactArea b = synthetic_area(600, 0.0, 0.1, 6);  // same size as a
  const ContactArea c = synthetic_area(800, -0.05, 0.0, 7);
  EXPECT_EQ(contact_difference(a, c), contact_difference(c, a));  // the smaller set is queried either way
  const Eigen::MatrixXd d = difference_matrix({a, b, c});
  EXPECT_EQ((d - d.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(d(0, 1), contact_difference(a, b));  // equal sizes: area 0 is the smaller
  EXPECT_EQ(d(1, 0), contact_difference(a, b));
  EXPECT_EQ(d(0, 2), contact_difference(a, c));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d(k, k), 0.0);
}

TEST(Difference, MatrixDoesNotDependOnThreadCount) {
  std::vector<ContactArea> areas;
  areas.reserve(12);
  for (int i = 0; i < 12; ++i) areas.push_back(synthetic_area(300 + 17 * i, 0.01 * i, 0.02 * (i % 3), 10 + i));
  DifferenceOptions one;
  one.threads = 1;
  DifferenceOptions many;
  many.threads = 5;
  const Eigen::MatrixXd d1 = difference_matrix(areas, one);
  const Eigen::MatrixXd d5 = difference_matrix(areas, many);
  EXPECT_EQ((d1 - d5).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(d1(3, 7), contact_difference(areas[3], areas[7]));
}

TEST(Difference, SeparatesDifferentShapes) {
  const ContactArea flat1 = synthetic_area(800, 0.0, 0.0, 20);
  const ContactArea flat2 = synthetic_area(800, 0.0, 0.0, 21);
  const ContactArea curved = synthetic_area(800, 0.08, 0.0, 22);
  EXPECT_LT(contact_difference(flat1, flat2), 0.01);
  EXPECT_GT(contact_difference(flat1, curved), 10 * contact_difference(flat1, flat2));
}

TEST(Difference, EmptyAreasAreRejected) {
  const ContactArea a = synthetic_area(10, 0.0, 0.0, 30);
  ContactArea empty;
  empty.object = "hollow";
  EXPECT_THROW_NAMING((void)contact_difference(a, empty), InvalidInput, "contact difference", "hollow");
  try {
    (void)difference_matrix({a, empty});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("hollow"), std::string::npos) << error.what();
  }
  EXPECT_EQ(difference_matrix({}).size(), 0);
}

}  // namespace
}  // namespace tipforge
