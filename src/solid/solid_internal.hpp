#pragma once
// Private helpers of the solid module, shared by its translation units. Only std, Eigen and
// tipforge types: CGAL stays inside cgal_solid.cpp.

#include "tipforge/core/mesh.hpp"
#include "tipforge/solid/mount.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace tipforge::solid_detail {

/// Twice the signed area of a polygon (positive when counter-clockwise).
[[nodiscard]] double twice_signed_area(const std::vector<Eigen::Vector2d>& polygon);

/// Triangulates a simple counter-clockwise polygon by ear clipping; consecutive duplicate and
/// collinear vertices must have been removed. Returns index triples, counter-clockwise.
/// \throws SolverError when no ear can be found (the polygon is not simple)
[[nodiscard]] std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Eigen::Vector2d>& polygon);

/// Removes consecutive duplicates (closer than `tolerance`) and vertices collinear with their
/// neighbours from a closed polygon.
[[nodiscard]] std::vector<Eigen::Vector2d> clean_polygon(std::vector<Eigen::Vector2d> polygon, double tolerance = 1e-9);

/// Closed outward-oriented prism: `profile` (counter-clockwise in the x-y plane) from z0 to z1 > z0.
[[nodiscard]] TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& profile, double z0, double z1);

/// Closed outward-oriented axis-aligned box from levels[a].front() to levels[a].back() along each
/// axis a, every face divided into the grid of the levels (sorted, distinct), two triangles per
/// cell. Splitting the body's faces along the lines where the pad block and the slot meet them keeps
/// the booleans away from near-degenerate crossings (a face diagonal through a pad vertex).
[[nodiscard]] TriangleMesh make_grid_box(const std::array<std::vector<double>, 3>& levels);

/// Sorted distinct levels: lo, hi and the values strictly between them (values within 1e-9 of a
/// kept level are dropped).
[[nodiscard]] std::vector<double> box_levels(double lo, double hi, std::vector<double> inner);

/// Area of the intersection of two convex counter-clockwise polygons (Sutherland–Hodgman).
[[nodiscard]] double convex_intersection_area(const std::vector<Eigen::Vector2d>& subject,
                                              const std::vector<Eigen::Vector2d>& clip);

/// The slot's cross-section (see MountGeometry::slot_profile) with its back edge at `back_y`.
struct SlotProfileInput {
  double centre_x = 0, web_half = 0, gusset = 0, flange_half = 0, flange_bottom = 0, flange_top = 0;
  double ridge_half = 0, ridge_height = 0, clearance = 0;
};
[[nodiscard]] std::vector<Eigen::Vector2d> slot_profile(const SlotProfileInput& in, double back_y);

/// Highest y of a closed polygon over x ∈ [lo, hi] (its edges clipped to the interval); −infinity
/// when no edge reaches the interval.
[[nodiscard]] double polygon_top_over(const std::vector<Eigen::Vector2d>& polygon, double lo, double hi);

/// Highest y of the polygon offset by a disc of `radius` over x ∈ [lo, hi]: the largest
/// q.y + √(radius² − d²) over the polygon's boundary points q, d the distance from q.x to [lo, hi]
/// (≤ radius); −infinity when no point is that close.
[[nodiscard]] double offset_top_over(const std::vector<Eigen::Vector2d>& polygon, double lo, double hi, double radius);

/// Least distance from p to the polygon's boundary.
[[nodiscard]] double distance_to_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// ∫ over x ∈ [lo, hi] of the piecewise-linear function through (xs[k], values[k]) (xs increasing;
/// 0 outside [xs.front(), xs.back()]).
[[nodiscard]] double integrate_polyline(const std::vector<double>& xs, const std::vector<double>& values, double lo,
                                        double hi);

/// The cut under a sinking pad, in T: the prism over the pad's footprint from the polyline
/// (xs[k], bottom_y[k]) (xs increasing: the pad's columns, the first and last on its side walls) up
/// to `top_y`, from z0 to z1 (the pad's end walls).
[[nodiscard]] TriangleMesh pad_cut_prism(const std::vector<double>& xs, const std::vector<double>& bottom_y,
                                         double top_y, double z0, double z1);

/// ((body − cut) − slot) ∪ pad with CGAL corefinement on Surface_mesh (cgal_solid.cpp); an empty
/// `cut` is skipped.
/// \throws SolverError when an operation fails (self-intersecting input, non-manifold output)
[[nodiscard]] TriangleMesh boolean_tip(const TriangleMesh& body, const TriangleMesh& slot, const TriangleMesh& pad,
                                       const TriangleMesh& cut = {});

/// Closed outward-oriented box of extents `size` about `centre`, its axes the columns of `rotation`.
[[nodiscard]] TriangleMesh oriented_box_mesh(const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                                             const Eigen::Matrix3d& rotation);

/// The extra boxes of a block mount (MountTemplate::block.boxes) as closed meshes in T.
[[nodiscard]] std::vector<TriangleMesh> block_box_meshes(const MountTemplate& mount);

/// The holes of a block mount as closed stepped cylinders in T (24-gons circumscribing the
/// circles), each starting `overshoot_mm` before its entry point.
[[nodiscard]] std::vector<TriangleMesh> block_hole_meshes(const MountTemplate& mount, double overshoot_mm);

/// ((body ∪ boxes…) − holes…) ∪ pad with CGAL corefinement, and the volume of the body part
/// before the pad is added (cgal_solid.cpp).
/// \throws SolverError as boolean_tip
[[nodiscard]] TriangleMesh boolean_block_tip(const TriangleMesh& body, const std::vector<TriangleMesh>& boxes,
                                             const std::vector<TriangleMesh>& holes, const TriangleMesh& pad,
                                             double& body_volume_mm3);

}  // namespace tipforge::solid_detail
