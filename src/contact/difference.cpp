#include "tipforge/contact/difference.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/parallel.hpp"

#include "area_index.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace tipforge {
namespace {

using contact_detail::AreaIndex;

/// Eq. 3 between two indexed areas: the smaller queried in the larger; equal sizes: `i` (the
/// lower index) is the smaller, so γ is symmetric.
double gamma(const AreaIndex& i, const AreaIndex& j) {
  const AreaIndex& from = j.size() < i.size() ? j : i;
  const AreaIndex& to = j.size() < i.size() ? i : j;
  return from.sum_squared_z_difference(to) / static_cast<double>(from.size());
}

}  // namespace

double contact_difference(const ContactArea& i, const ContactArea& j) {
  if (i.points.empty() || j.points.empty()) {
    throw InvalidInput("contact difference: the contact area of " + (i.points.empty() ? i.describe() : j.describe()) +
                       " holds no point (expected at least one point)");
  }
  return gamma(AreaIndex(i.points), AreaIndex(j.points));
}

Eigen::MatrixXd difference_matrix(const std::vector<ContactArea>& areas, const DifferenceOptions& options) {
  const std::size_t n = areas.size();
  for (const ContactArea& area : areas) {
    if (area.points.empty()) {
      throw InvalidInput("difference matrix: the contact area of " + area.describe() +
                         " holds no point (expected at least one point)");
    }
  }
  // Indexes first (one per area), then every cell i < j independently.
  std::vector<AreaIndex> indexes;
  indexes.reserve(n);
  for (const ContactArea& area : areas) indexes.emplace_back(area.points);

  std::vector<std::pair<std::size_t, std::size_t>> cells;
  cells.reserve(n * (n > 0 ? n - 1 : 0) / 2);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) cells.emplace_back(i, j);
  }
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  parallel_for(cells.size(), options.threads, [&](std::size_t c) {
    const auto [i, j] = cells[c];
    const double value = gamma(indexes[i], indexes[j]);
    matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = value;
    matrix(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = value;
  });
  return matrix;
}

}  // namespace tipforge
