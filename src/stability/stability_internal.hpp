#pragma once
// Private to the stability module: the contact set of a grasp and the pull LPs (GLPK stays in lp.cpp).

#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/stability/stability.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace tipforge::stability_detail {

/// One pad point in contact, object frame.
struct Contact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< mm
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit outward object normal
  int finger = 0;                                     ///< 0 or 1
};

/// Everything the six LPs of one grasp need.
struct PullProblem {
  std::vector<Contact> contacts;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< moment reference, mm
  double lever_scale_mm = 1;                            ///< moment rows are divided by this
  std::array<Eigen::Vector3d, 2> closing{};             ///< −o_j, unit
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  ///< finger 1's axes (columns), pull directions
};

/// Status of one pull LP.
enum class LpStatus { optimal, unbounded, infeasible };

/// The six pulls of one grasp (±X, ±Y, ±Z of `frame`), uncapped.
struct PullSolution {
  std::array<double, 6> value{};
  std::array<LpStatus, 6> status{};
  std::size_t columns = 0;    ///< cone columns of the whole LP
  std::size_t generated = 0;  ///< of those, added to the restricted problems
  int iterations = 0;
};

/// Builds one LP over the problem's cone columns and solves it for the six directions, warm-started
/// from the previous direction's basis. \throws SolverError when GLPK fails
[[nodiscard]] PullSolution solve_pulls(const PullProblem& problem, const StabilityOptions& options);

/// The surface point nearest to `point` (object frame, mm), the search started at `hint_face`
/// (StabilityObject::no_hint for none).
[[nodiscard]] ClosestPoint closest_point(const StabilityObject& object, const Eigen::Vector3d& point,
                                         std::size_t hint_face);
/// StabilityObject::signed_distance of `point` from its closest point `cp`.
[[nodiscard]] double signed_distance_from(const StabilityObject& object, const Eigen::Vector3d& point,
                                          const ClosestPoint& cp);
/// StabilityObject::query of `point` from its closest point `cp`.
[[nodiscard]] StabilityObject::Query query_from(const StabilityObject& object, const Eigen::Vector3d& point,
                                                const ClosestPoint& cp, const Eigen::Vector3d& pad_normal);

/// Appends the pad's points with signed distance ≤ compliance_mm, with their contact normals.
void pad_contacts(const StabilityObject& object, const PlacedPad& pad, int finger, double compliance_mm,
                  std::vector<Contact>& out);
/// \throws InvalidInput for mismatched normals, a non-unit opening or a non-finite point
void validate_grasp(const StabilityGrasp& grasp);
/// Contacts of both pads, the centre of mass, finger 1's axes and the closing directions.
[[nodiscard]] PullProblem pull_problem(const StabilityObject& object, const StabilityGrasp& grasp,
                                       const StabilityOptions& options);
/// The six LPs, capped, with the minima (all infeasible when a finger touches nothing).
[[nodiscard]] StabilityResult finish(const PullProblem& problem, const StabilityOptions& options);

}  // namespace tipforge::stability_detail
