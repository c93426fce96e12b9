// Pull test of one grasp: contacts from the placed pads, the six LPs, caps and minima.

#include "tipforge/stability/stability.hpp"

#include "stability_internal.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tipforge {
namespace {

std::string num(double v) {
  return format_number(v);
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidInput(message);
}

}  // namespace

const char* pull_direction_name(PullDirection direction) {
  static constexpr std::array<const char*, 6> names{"+x", "-x", "+y", "-y", "+z", "-z"};
  return names[static_cast<std::size_t>(direction)];
}

void validate_stability_options(const StabilityOptions& o) {
  require(std::isfinite(o.friction) && o.friction >= 0,
          "stability: friction (μ) must be a finite number ≥ 0, got " + num(o.friction));
  require(std::isfinite(o.grip_force_n) && o.grip_force_n > 0,
          "stability: grip_force_n (F per finger) must be a finite number > 0 N, got " + num(o.grip_force_n));
  require(std::isfinite(o.compliance_mm) && o.compliance_mm >= 0,
          "stability: compliance_mm must be a finite number ≥ 0 mm, got " + num(o.compliance_mm));
  require(std::isfinite(o.pull_cap_n) && o.pull_cap_n > 0,
          "stability: pull_cap_n must be a finite number > 0 N, got " + num(o.pull_cap_n));
  require(o.cone_edges >= 8 && o.cone_edges % 4 == 0 && o.cone_edges <= 64,
          "stability: cone_edges must be a multiple of 4 in 8 … 64, got " + std::to_string(o.cone_edges));
}

void validate_robustness_options(const RobustnessOptions& o) {
  require(o.samples >= 0 && o.samples <= 100000,
          "stability: robustness samples must be in 0 … 100000, got " + std::to_string(o.samples));
  require(std::isfinite(o.sigma_mm) && o.sigma_mm >= 0,
          "stability: robustness sigma_mm must be a finite number ≥ 0, got " + num(o.sigma_mm));
  require(std::isfinite(o.sigma_deg) && o.sigma_deg >= 0 && o.sigma_deg <= 90,
          "stability: robustness sigma_deg must be in 0 … 90 degrees, got " + num(o.sigma_deg));
  require(std::isfinite(o.threshold_n) && o.threshold_n >= 0,
          "stability: robustness threshold_n must be a finite number ≥ 0 N, got " + num(o.threshold_n));
}

PlacedPad placed_pad_from_grid(const RigidTransform& frame, int count_x, int count_y, double width_mm, double length_mm,
                               const std::vector<double>& heights, double offset_mm) {
  require(count_x >= 2 && count_y >= 2, "placed_pad_from_grid: expected at least 2 × 2 grid nodes, got " +
                                            std::to_string(count_x) + " × " + std::to_string(count_y));
  require(heights.size() == static_cast<std::size_t>(count_x) * static_cast<std::size_t>(count_y),
          "placed_pad_from_grid: expected " + std::to_string(count_x * count_y) + " heights, got " +
              std::to_string(heights.size()));
  require(std::isfinite(width_mm) && width_mm > 0 && std::isfinite(length_mm) && length_mm > 0,
          "placed_pad_from_grid: pad size must be positive, got " + num(width_mm) + " × " + num(length_mm) + " mm");
  require(std::isfinite(offset_mm), "placed_pad_from_grid: the pad offset is not finite");
  PlacedPad pad;
  pad.frame = frame;
  pad.opening = -frame.rotation.col(2);
  const double dx = width_mm / (count_x - 1);
  const double dy = length_mm / (count_y - 1);
  const auto at = [&](int i, int j) {
    return heights[static_cast<std::size_t>(j) * static_cast<std::size_t>(count_x) + static_cast<std::size_t>(i)];
  };
  pad.points.reserve(heights.size());
  pad.normals.reserve(heights.size());
  for (int j = 0; j < count_y; ++j) {
    for (int i = 0; i < count_x; ++i) {
      const double h = at(i, j);
      require(std::isfinite(h), "placed_pad_from_grid: height at node (" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is not finite");
      pad.points.emplace_back(-0.5 * width_mm + i * dx, -0.5 * length_mm + j * dy, h + offset_mm);
      const int i0 = std::max(0, i - 1);
      const int i1 = std::min(count_x - 1, i + 1);
      const int j0 = std::max(0, j - 1);
      const int j1 = std::min(count_y - 1, j + 1);
      const double sx = (at(i1, j) - at(i0, j)) / ((i1 - i0) * dx);
      const double sy = (at(i, j1) - at(i, j0)) / ((j1 - j0) * dy);
      pad.normals.push_back(Eigen::Vector3d(-sx, -sy, 1).normalized());
    }
  }
  return pad;
}

namespace stability_detail {

/// The pad's contacts: points with signed distance ≤ c, with their contact normals.
void pad_contacts(const StabilityObject& object, const PlacedPad& pad, int finger, double compliance_mm,
                  std::vector<Contact>& out) {
  const Eigen::Matrix3d& r = pad.frame.rotation;
  const Eigen::Vector3d z = r.col(2);
  // Neighbouring pad points have neighbouring closest points: each search starts from the last face.
  std::size_t hint = StabilityObject::no_hint;
  for (std::size_t k = 0; k < pad.points.size(); ++k) {
    const Eigen::Vector3d p = pad.frame.apply(pad.points[k]);
    const Eigen::Vector3d m = pad.normals.empty() ? z : Eigen::Vector3d(r * pad.normals[k]);
    const StabilityObject::Query q = object.query(p, m, hint);
    hint = q.face;
    if (q.signed_distance_mm <= compliance_mm) out.push_back({p, q.normal, finger});
  }
}

void validate_grasp(const StabilityGrasp& grasp) {
  for (int j = 0; j < 2; ++j) {
    const PlacedPad& pad = grasp.pads[static_cast<std::size_t>(j)];
    const std::string who = "stability: finger " + std::to_string(j + 1) + "'s pad";
    require(pad.normals.empty() || pad.normals.size() == pad.points.size(),
            who + " has " + std::to_string(pad.normals.size()) + " normals for " + std::to_string(pad.points.size()) +
                " points (expected one per point, or none)");
    require(pad.opening.allFinite() && std::abs(pad.opening.norm() - 1) < 1e-6,
            who + " opening direction must be a unit vector");
    for (const Eigen::Vector3d& p : pad.points) require(p.allFinite(), who + " has a non-finite point");
  }
}

/// Contacts of both pads and the problem around them.
PullProblem pull_problem(const StabilityObject& object, const StabilityGrasp& grasp, const StabilityOptions& options) {
  PullProblem problem;
  problem.com = object.centre_of_mass();
  problem.lever_scale_mm = std::max(1.0, object.size_mm());
  problem.frame = grasp.pads[0].frame.rotation;
  for (int j = 0; j < 2; ++j) {
    const PlacedPad& pad = grasp.pads[static_cast<std::size_t>(j)];
    problem.closing[static_cast<std::size_t>(j)] = -pad.opening;
    pad_contacts(object, pad, j, options.compliance_mm, problem.contacts);
  }
  return problem;
}

StabilityResult finish(const PullProblem& problem, const StabilityOptions& options) {
  StabilityResult result;
  result.model = options;
  for (const Contact& c : problem.contacts) ++result.contacts[static_cast<std::size_t>(c.finger)];
  if (result.contacts[0] == 0 || result.contacts[1] == 0) {
    // A finger that touches nothing cannot take its share of the squeeze: no equilibrium.
    result.infeasible.fill(true);
    return result;
  }
  const PullSolution solution = solve_pulls(problem, options);
  result.lp_columns = solution.columns;
  result.lp_generated = solution.generated;
  result.lp_iterations = solution.iterations;
  for (std::size_t k = 0; k < 6; ++k) {
    result.unbounded[k] = solution.status[k] == LpStatus::unbounded;
    result.infeasible[k] = solution.status[k] == LpStatus::infeasible;
    result.pull_n[k] = std::min(options.pull_cap_n, solution.value[k]);
  }
  result.min_n = std::min({result.pull_n[0], result.pull_n[1], result.pull_n[4], result.pull_n[5]});
  result.min_all_n = *std::min_element(result.pull_n.begin(), result.pull_n.end());
  return result;
}

}  // namespace stability_detail

StabilityResult grasp_stability(const StabilityObject& object, const StabilityGrasp& grasp,
                                const StabilityOptions& options) {
  validate_stability_options(options);
  stability_detail::validate_grasp(grasp);
  return stability_detail::finish(stability_detail::pull_problem(object, grasp, options), options);
}

}  // namespace tipforge
