#pragma once
/// \file
/// Closed, outward-oriented triangle meshes of simple shape primitives (mm), and the built-in
/// training set of the paper (§VI-A: "a set of 6 training objects, which are simple shape
/// primitives"), sized so that grasps across them fit the Baxter electric gripper
/// (pad-to-pad opening about 20 … 60 mm; every grasp width used here is 25 … 55 mm).
///
/// Every builder returns one closed 2-manifold component, counter-clockwise seen from outside,
/// whose curved surfaces are smooth at fingertip scale (chord error well below 0.1 mm for the
/// defaults) and whose triangles are well shaped with edges of about `max_edge_mm` (at most twice),
/// so surface sampling and CGAL operations behave. The axis of a solid of revolution or prism is
/// +Z; training shapes are centred on the centre of their bounding box.

#include "tipforge/core/mesh.hpp"

#include <string>
#include <vector>

namespace tipforge {

/// One built-in training shape.
struct ExampleShape {
  std::string name;                ///< unique name, e.g. "box" (also the file stem `tipforge shapes` writes)
  TriangleMesh mesh;               ///< closed, outward-oriented, mm
  double analytic_volume_mm3 = 0;  ///< volume of the exact solid the mesh approximates, mm³
  std::string description;         ///< one line: dimensions and which local geometry it offers
};

/// Axis-aligned box of size sx × sy × sz (mm) centred at the origin; every face is a regular
/// grid of cells no longer than `max_edge_mm` per side, each split into two triangles.
/// \pre sx, sy, sz, max_edge_mm > 0 and finite
/// \throws InvalidInput for a non-positive or non-finite size
[[nodiscard]] TriangleMesh make_box(double sx, double sy, double sz, double max_edge_mm = 1.0);

/// Cylinder of radius `radius` and height `height` (mm), axis along Z, centred at the origin.
/// The rim has max(`segments`, 2πr/`max_edge_mm`) vertices; the side is split into rings at most
/// `max_edge_mm` apart and the caps into concentric rings.
/// \pre radius, height, max_edge_mm > 0, segments ≥ 3
/// \throws InvalidInput for a bad parameter
[[nodiscard]] TriangleMesh make_cylinder(double radius, double height, int segments = 128, double max_edge_mm = 1.0);

/// Sphere of radius `radius` (mm) centred at the origin, built from latitude rings whose vertex
/// count follows the ring's circumference (max(`segments`, 2πr/`max_edge_mm`) on the equator), so
/// triangles stay near-regular up to the poles.
/// \pre radius, max_edge_mm > 0, segments ≥ 3
/// \throws InvalidInput for a bad parameter
[[nodiscard]] TriangleMesh make_sphere(double radius, int segments = 128, double max_edge_mm = 1.0);

/// Right circular cone, base radius `radius` at z = −height/2, apex at z = +height/2 (mm).
/// \pre radius, height, max_edge_mm > 0, segments ≥ 3
/// \throws InvalidInput for a bad parameter
[[nodiscard]] TriangleMesh make_cone(double radius, double height, int segments = 128, double max_edge_mm = 1.0);

/// Right prism over a convex polygon: `polygon` (x, y in mm, counter-clockwise, at least 3
/// corners) extruded from z = −length/2 to +length/2. The polygon is not re-centred.
/// \pre polygon convex and counter-clockwise with no repeated corner; length, max_edge_mm > 0
/// \throws InvalidInput when the polygon has fewer than 3 corners, is not convex and
///         counter-clockwise, or a size is not positive
[[nodiscard]] TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& polygon, double length,
                                      double max_edge_mm = 1.0);

/// Right prism over a regular polygon with `sides` sides of length `side_mm`, centred at the
/// origin, one side parallel to X at the bottom (−y).
/// \pre sides ≥ 3, side_mm, length, max_edge_mm > 0
/// \throws InvalidInput for a bad parameter
[[nodiscard]] TriangleMesh make_regular_prism(int sides, double side_mm, double length, double max_edge_mm = 1.0);

/// Names of the built-in training shapes, in their fixed order:
/// box, cylinder, sphere, cone, triangular_prism, hexagonal_prism.
[[nodiscard]] std::vector<std::string> training_shape_names();

/// Builds one training shape by name.
/// \throws InvalidInput naming the shape and listing the valid names when `name` is unknown
[[nodiscard]] ExampleShape make_training_shape(const std::string& name);

/// All training shapes, in the order of training_shape_names().
[[nodiscard]] std::vector<ExampleShape> training_shapes();

}  // namespace tipforge
