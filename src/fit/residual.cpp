#include "tipforge/fit/residual.hpp"

#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tipforge {
namespace {

void check_area(const std::vector<Eigen::Vector3d>& area) {
  if (area.empty())
    throw InvalidInput("fit: residuals of an empty contact area requested; expected at least one point");
  for (std::size_t k = 0; k < area.size(); ++k) {
    if (!area[k].allFinite()) {
      std::ostringstream message;
      message << "fit: contact area point " << k << " has a non-finite coordinate; expected finite x, y, z in mm";
      throw InvalidInput(message.str());
    }
  }
}

ResidualStats summarise(std::vector<double> residuals) {
  ResidualStats stats;
  double sum_squares = 0;
  double sum_abs = 0;
  for (double r : residuals) {
    sum_squares += r * r;
    sum_abs += std::abs(r);
    stats.max_abs_mm = std::max(stats.max_abs_mm, std::abs(r));
  }
  const auto n = static_cast<double>(residuals.size());
  stats.rms_mm = std::sqrt(sum_squares / n);
  stats.mean_abs_mm = sum_abs / n;
  stats.residuals_mm = std::move(residuals);
  return stats;
}

}  // namespace

ResidualStats surface_residuals(const BezierPatch& surface, const std::vector<Eigen::Vector3d>& area) {
  check_area(area);
  std::vector<double> residuals;
  residuals.reserve(area.size());
  for (const Eigen::Vector3d& p : area) residuals.push_back(p.z() - surface.height_at(p.x(), p.y()));
  return summarise(std::move(residuals));
}

ResidualStats flat_residuals(const std::vector<Eigen::Vector3d>& area) {
  check_area(area);
  std::vector<double> residuals;
  residuals.reserve(area.size());
  for (const Eigen::Vector3d& p : area) residuals.push_back(p.z());
  return summarise(std::move(residuals));
}

}  // namespace tipforge
