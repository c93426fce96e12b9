// check_mount_fit: a tip on the maker's finger mesh (tipforge mount-check; docs/mounts.md, "Fit").

#include "tipforge/plan/mount_check.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/solid/solid.hpp"
#include "tipforge/stability/stability.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace tipforge {
namespace {

/// The maker's mesh in T without the triangles that have a vertex strictly inside the replaced box.
TriangleMesh kept_part(const TriangleMesh& finger, const MountFit& fit) {
  TriangleMesh placed;
  placed.vertices.reserve(finger.vertices.size());
  for (const Eigen::Vector3d& v : finger.vertices) {
    if (!v.allFinite()) throw InvalidInput("mount-check: the finger mesh has a non-finite vertex");
    placed.vertices.push_back(fit.mesh_to_tip.apply(v));
  }
  const Eigen::AlignedBox3d& r = fit.replaced;
  auto replaced = [&](int k) {
    const Eigen::Vector3d& p = placed.vertices[static_cast<std::size_t>(k)];
    return !r.isEmpty() && (p.array() > r.min().array()).all() && (p.array() < r.max().array()).all();
  };
  for (const auto& f : finger.faces) {
    for (const int k : f) {
      if (k < 0 || static_cast<std::size_t>(k) >= placed.vertices.size()) {
        throw InvalidInput("mount-check: a face of the finger mesh indexes a missing vertex");
      }
    }
    if (!replaced(f[0]) && !replaced(f[1]) && !replaced(f[2])) placed.faces.push_back(f);
  }
  // Keep only the vertices the kept faces use: the distances are measured from them.
  TriangleMesh kept;
  std::vector<int> index(placed.vertices.size(), -1);
  for (auto f : placed.faces) {
    for (int& k : f) {
      int& to = index[static_cast<std::size_t>(k)];
      if (to < 0) {
        to = static_cast<int>(kept.vertices.size());
        kept.vertices.push_back(placed.vertices[static_cast<std::size_t>(k)]);
      }
      k = to;
    }
    kept.faces.push_back(f);
  }
  return kept;
}

/// Least distance from the vertices of `from` to the surface of `to`, and where.
void closest_between(const TriangleMesh& from, const TriangleMesh& to, bool from_is_tip, MountCheckResult& out) {
  if (from.faces.empty() || to.faces.empty()) return;
  const AabbTree tree(to);
  for (const Eigen::Vector3d& v : from.vertices) {
    const ClosestPoint c = tree.closest_point(v);
    const double d = (c.point - v).norm();
    if (d < out.clearance_mm) {
      out.clearance_mm = d;
      out.closest_tip = from_is_tip ? v : c.point;
      out.closest_finger = from_is_tip ? c.point : v;
    }
  }
}

/// Points of `mesh` where an overlap is deepest when the other mesh is a slightly offset copy of a
/// face of it: the vertices and points every `spacing` mm along the edges (a rail's flange corner
/// is an edge whose ends may lie outside the overlap).
std::vector<Eigen::Vector3d> overlap_probes(const TriangleMesh& mesh, double spacing) {
  std::vector<Eigen::Vector3d> probes = mesh.vertices;
  for (const auto& f : mesh.faces) {
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[static_cast<std::size_t>(e)])];
      const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(f[static_cast<std::size_t>((e + 1) % 3)])];
      const int steps = static_cast<int>(std::ceil((b - a).norm() / spacing));
      for (int k = 1; k < steps; ++k) probes.push_back(a + (b - a) * (static_cast<double>(k) / steps));
    }
  }
  return probes;
}

/// Deepest point of `probes` inside the closed `solid`, kept in `out` when deeper than the one there.
void deepest_inside(const std::vector<Eigen::Vector3d>& probes, const StabilityObject& solid, MountCheckResult& out) {
  std::size_t hint = StabilityObject::no_hint;
  for (const Eigen::Vector3d& p : probes) {
    const double d = solid.signed_distance(p, hint, &hint);
    if (-d > out.overlap_mm) {
      out.overlap_mm = -d;
      out.closest_tip = p;  // a point of both
      out.closest_finger = p;
    }
  }
}

/// How deep the kept mesh and the tip overlap (MountCheckResult::overlap_mm).
void measure_overlap(const TriangleMesh& kept, const TriangleMesh& tip, MountCheckResult& out) {
  constexpr double probe_spacing_mm = 0.25;
  deepest_inside(overlap_probes(kept, probe_spacing_mm), StabilityObject(tip), out);
  const StabilityObject finger(kept);
  if (finger.closed()) deepest_inside(tip.vertices, finger, out);
}

}  // namespace

MountCheckResult check_mount_fit(const MountTemplate& mount, const GripperModel& gripper,
                                 const GripperConfiguration& config, const TriangleMesh& finger,
                                 const MountCheckOptions& options) {
  validate_mount_template(mount);
  validate_gripper_model(gripper);
  if (finger.faces.empty()) throw InvalidInput("mount-check: the finger mesh has no triangles");
  const TriangleMesh tip =
      options.tip ? *options.tip
                  : build_fingertip_solid(
                        PadSurface{[](double, double) { return 0.0; }, mount.pad.width_mm, mount.pad.length_mm}, mount)
                        .mesh;
  if (tip.faces.empty()) throw InvalidInput("mount-check: the tip mesh has no triangles");
  MountCheckResult out;
  const TriangleMesh kept = kept_part(finger, mount.fit);
  out.finger_triangles = finger.faces.size();
  out.kept_triangles = kept.faces.size();
  out.tip_triangles = tip.faces.size();
  out.stated_clearance_mm = mount.fit.clearance_mm;
  out.clearance_mm = std::numeric_limits<double>::infinity();
  if (!kept.faces.empty()) {
    out.intersects = meshes_intersect(kept, tip);
    closest_between(tip, kept, true, out);
    closest_between(kept, tip, false, out);
  }
  if (out.intersects) {
    out.clearance_mm = 0;
    measure_overlap(kept, tip, out);
  }
  constexpr double tolerance_mm = 0.01;
  out.clearance_kept = out.stated_clearance_mm < 0
                           ? out.overlap_mm <= -out.stated_clearance_mm + tolerance_mm
                           : !out.intersects && out.clearance_mm >= out.stated_clearance_mm - tolerance_mm;
  RigidTransform reference = mount.fingertip_to_tip;
  reference.translation += mount.fingertip_to_tip.rotation.col(2) * options.pad_offset_mm;
  out.range = opening_range(gripper, config, reference, reference);
  return out;
}

}  // namespace tipforge
