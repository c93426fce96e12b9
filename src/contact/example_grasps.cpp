#include "tipforge/contact/example_grasps.hpp"

#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/random.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tipforge {
namespace {

std::string format_mm(double value) {
  return format_number(value, 3, NumberStyle::fixed);
}

std::string format_point(const Eigen::Vector3d& p) {
  return "(" + format_mm(p.x()) + ", " + format_mm(p.y()) + ", " + format_mm(p.z()) + ")";
}

/// "job.yaml:12: objects 'box' grasps[0]" — where a grasp is written.
std::string grasp_location(const GraspSpec& spec, const ObjectSpec& object, std::size_t index) {
  std::string where;
  const SourceLocation& loc = spec.where.file.empty() ? object.where : spec.where;
  if (!loc.file.empty()) {
    where = loc.file.string();
    if (loc.line > 0) where += ":" + std::to_string(loc.line);
    where += ": ";
  }
  return where + "objects '" + object.name + "' grasps[" + std::to_string(index) + "]";
}

/// SplitMix64 finaliser of seed and stream: independent, well-mixed seeds per line.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  return split_mix64(seed + 0x9E3779B97F4A7C15ULL * stream);
}

/// Unit vector orthogonal to `axis` (unit), chosen deterministically.
Eigen::Vector3d any_orthogonal(const Eigen::Vector3d& axis) {
  Eigen::Index smallest = 0;
  axis.cwiseAbs().minCoeff(&smallest);
  Eigen::Vector3d helper = Eigen::Vector3d::Zero();
  helper[smallest] = 1.0;
  return axis.cross(helper).normalized();
}

void check_auto_options(const AutoGraspOptions& options, int count) {
  if (count < 0) throw InvalidInput("automatic grasps: the grasp count must be >= 0, got " + std::to_string(count));
  if (!(options.min_opening_mm > 0.0) || !(options.max_opening_mm >= options.min_opening_mm) ||
      !std::isfinite(options.max_opening_mm)) {
    throw InvalidInput("grasping: the opening range [" + format_mm(options.min_opening_mm) + ", " +
                       format_mm(options.max_opening_mm) +
                       "] mm is impossible (expected 0 < min_opening_mm <= max_opening_mm, finite)");
  }
  if (!(options.antipodal_tolerance >= 0.0) || !std::isfinite(options.antipodal_tolerance)) {
    throw InvalidInput("grasping.antipodal_tolerance: expected a finite number >= 0, got " +
                       std::to_string(options.antipodal_tolerance));
  }
  if (options.lines <= 0) {
    throw InvalidInput("automatic grasps: the line count must be positive, got " + std::to_string(options.lines));
  }
  if (!(options.centre_radius_fraction >= 0.0) || !std::isfinite(options.centre_radius_fraction)) {
    throw InvalidInput("automatic grasps: centre_radius_fraction must be a finite number >= 0");
  }
}

/// D(a, b) of automatic_grasps(): mean contact distance over the bounding-box diagonal plus the
/// angle between the unsigned axes over π/2.
double grasp_distance(const Grasp& a, const Grasp& b, double diagonal) {
  const double same = (a.c1 - b.c1).norm() + (a.c2 - b.c2).norm();
  const double swapped = (a.c1 - b.c2).norm() + (a.c2 - b.c1).norm();
  const double position = 0.5 * std::min(same, swapped);
  const Eigen::Vector3d axis_a = (a.c2 - a.c1).normalized();
  const Eigen::Vector3d axis_b = (b.c2 - b.c1).normalized();
  const double angle = std::acos(std::clamp(std::abs(axis_a.dot(axis_b)), 0.0, 1.0));
  return position / diagonal + angle / (0.5 * pi);
}

/// A pose given without a width: the contacts are the first and last crossing of the closing line
/// with the mesh, as the fingers closing from outside would meet it.
void cast_contacts(const GraspSpec& spec, const ObjectSpec& object, const std::string& where, const AabbTree& tree,
                   Grasp& grasp) {
  const Eigen::Vector3d origin = 0.5 * (spec.c1 + spec.c2) * object.scale_to_mm;
  const Eigen::Vector3d axis = spec.c2 - spec.c1;
  if (!origin.allFinite() || !axis.allFinite() || !(axis.norm() > 0.0)) {
    throw InvalidInput(where + ": the pose's closing line is not finite");
  }
  const std::vector<LineHit> hits = tree.line_intersections(origin, axis.normalized());
  if (hits.size() < 2) {
    throw InvalidInput(where + ": the closing line of the pose through " + format_point(origin) + " mm misses '" +
                       object.name + "' (" + std::to_string(hits.size()) +
                       " crossing; give the row a width, or check the pose's unit and convention)");
  }
  grasp.c1 = hits.front().point;
  grasp.n1 = hits.front().normal;
  grasp.c2 = hits.back().point;
  grasp.n2 = hits.back().normal;
}

}  // namespace

Grasp snap_grasp(const GraspSpec& spec, const ObjectSpec& object, std::size_t index, const AabbTree& tree,
                 const SnapOptions& options) {
  const std::string where = grasp_location(spec, object, index);
  const double scale = object.scale_to_mm;
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw InvalidInput(where + ": the object's unit scale " + std::to_string(scale) + " is not a positive number");
  }
  Grasp grasp;
  grasp.label = spec.label;
  const auto snap = [&](const Eigen::Vector3d& given, const char* field, Eigen::Vector3d& point,
                        Eigen::Vector3d& normal) {
    if (!given.allFinite()) throw InvalidInput(where + "." + field + ": expected three finite coordinates");
    const Eigen::Vector3d mm = given * scale;
    const ClosestPoint closest = tree.closest_point(mm);
    if (closest.distance > options.limit_mm) {
      throw InvalidInput(where + "." + field + ": the contact " + format_point(mm) + " mm is " +
                         format_mm(closest.distance) + " mm from the surface of '" + object.name +
                         "' (expected within grasping.snap_limit_mm = " + format_mm(options.limit_mm) +
                         " mm; coordinates are in the object's unit '" + object.unit + "')");
    }
    if (closest.distance > options.warning_mm) {
      log_warning(where + "." + field + ": the contact " + format_point(mm) + " mm was moved " +
                  format_mm(closest.distance) + " mm onto the surface of '" + object.name + "'");
    }
    point = closest.point;
    normal = closest.normal;
  };
  if (spec.contacts_on_line) {
    cast_contacts(spec, object, where, tree, grasp);
  } else {
    snap(spec.c1, "c1", grasp.c1, grasp.n1);
    snap(spec.c2, "c2", grasp.c2, grasp.n2);
  }

  const Eigen::Vector3d axis = grasp.c2 - grasp.c1;
  if (!(axis.norm() > 1e-9)) {
    throw InvalidInput(where + ": c1 and c2 meet the surface at the same point " + format_point(grasp.c1) +
                       " mm (expected two distinct contacts)");
  }
  const Eigen::Vector3d unit_axis = axis.normalized();
  if (!spec.t.allFinite() || !(spec.t.norm() > 0.0)) {
    throw InvalidInput(where + ".t: expected a non-zero finite finger direction");
  }
  const Eigen::Vector3d t_unit = spec.t.normalized();
  const Eigen::Vector3d t_perp = t_unit - t_unit.dot(unit_axis) * unit_axis;
  if (t_perp.norm() < 1e-3) {
    throw InvalidInput(where + ".t: the finger direction " + format_point(spec.t) +
                       " is parallel to the grasp axis c2 - c1 (expected a direction across the axis)");
  }
  grasp.t = t_perp.normalized();
  return grasp;
}

namespace {

/// Automatic grasp candidates with their |n1 + n2|.
struct GraspCandidates {
  std::vector<Grasp> grasps;
  std::vector<double> antipodality;
};

/// Alg. 2's getContacts: `options.lines` random lines through a ball about the cloud's centroid,
/// each kept as a grasp when its outermost hits are within the opening range and antipodal enough.
/// Each line has its own generator seeded from (seed, line), and uniform numbers come from the raw
/// 64-bit output, so the candidates are the same with every standard library.
GraspCandidates candidate_grasps(const AabbTree& tree, const Eigen::Vector3d& centroid, double radius,
                                 const AutoGraspOptions& options, std::uint64_t seed) {
  GraspCandidates candidates;
  for (int line = 0; line < options.lines; ++line) {
    UniformDraw unit(mix_seed(seed, static_cast<std::uint64_t>(line)));
    const double alpha = 2.0 * pi * unit();
    const double beta = std::asin(2.0 * unit() - 1.0);  // uniform directions on the sphere
    const double phi = 2.0 * pi * unit();               // finger direction about the axis
    Eigen::Vector3d offset;                             // uniform in the unit ball by rejection
    do {
      offset = Eigen::Vector3d(2.0 * unit() - 1.0, 2.0 * unit() - 1.0, 2.0 * unit() - 1.0);
    } while (offset.squaredNorm() > 1.0);
    const Eigen::Vector3d centre = centroid + radius * offset;
    const Eigen::Vector3d d(std::cos(beta) * std::cos(alpha), std::cos(beta) * std::sin(alpha), std::sin(beta));

    const std::vector<LineHit> hits = tree.line_intersections(centre, d);
    if (hits.size() < 2) continue;
    const LineHit& first = hits.front();
    const LineHit& last = hits.back();
    const double opening = (last.point - first.point).norm();
    if (opening < options.min_opening_mm || opening > options.max_opening_mm) continue;
    const double antipodal = (first.normal + last.normal).norm();
    if (antipodal > options.antipodal_tolerance) continue;

    Grasp grasp;
    grasp.c1 = first.point;
    grasp.c2 = last.point;
    grasp.n1 = first.normal;
    grasp.n2 = last.normal;
    const Eigen::Vector3d axis = (grasp.c2 - grasp.c1).normalized();
    const Eigen::Vector3d u = any_orthogonal(axis);
    const Eigen::Vector3d v = axis.cross(u);
    grasp.t = (std::cos(phi) * u + std::sin(phi) * v).normalized();
    grasp.label = "auto";
    grasp.automatic = true;
    candidates.grasps.push_back(grasp);
    candidates.antipodality.push_back(antipodal);
  }
  return candidates;
}

/// Greedy farthest-point selection of up to `count` accepted candidates; the first pick is the
/// most antipodal candidate. Distances are grasp_distance with the object's `diagonal`.
std::vector<Grasp> farthest_grasps(const GraspCandidates& candidates, int count, double diagonal,
                                   const std::function<bool(const Grasp&)>& accept) {
  const std::vector<Grasp>& grasps = candidates.grasps;
  std::vector<Grasp> chosen;
  std::vector<bool> used(grasps.size(), false);
  std::vector<double> min_distance(grasps.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count) {
    std::size_t best = grasps.size();
    for (std::size_t c = 0; c < grasps.size(); ++c) {
      if (used[c]) continue;
      if (best == grasps.size()) {
        best = c;
        continue;
      }
      const bool better = chosen.empty() ? candidates.antipodality[c] < candidates.antipodality[best]
                                         : min_distance[c] > min_distance[best];
      if (better) best = c;
    }
    if (best == grasps.size()) break;
    used[best] = true;
    if (accept && !accept(grasps[best])) continue;
    chosen.push_back(grasps[best]);
    for (std::size_t c = 0; c < grasps.size(); ++c) {
      if (!used[c]) min_distance[c] = std::min(min_distance[c], grasp_distance(grasps[c], grasps[best], diagonal));
    }
  }
  return chosen;
}

}  // namespace

std::vector<Grasp> automatic_grasps(const AabbTree& tree, const PointCloud& cloud, int count,
                                    const AutoGraspOptions& options, std::uint64_t seed,
                                    const std::function<bool(const Grasp&)>& accept) {
  check_auto_options(options, count);
  if (cloud.empty()) throw InvalidInput("automatic grasps: the object's point cloud is empty");
  if (count == 0) return {};

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : cloud.points) {
    centroid += p;
    box.extend(p);
  }
  centroid /= static_cast<double>(cloud.size());
  const double diagonal = std::max(box.diagonal().norm(), 1e-9);
  const double radius = options.centre_radius_fraction * 0.5 * box.sizes().minCoeff();
  return farthest_grasps(candidate_grasps(tree, centroid, radius, options, seed), count, diagonal, accept);
}

}  // namespace tipforge
