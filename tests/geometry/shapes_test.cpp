#include "tipforge/geometry/shapes.hpp"

#include "expect_error.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace tipforge {
namespace {

constexpr double pi = 3.14159265358979323846;

// Closed, 2-manifold, one component, outward-oriented, volume within `tolerance` of `expected`.
void expect_good_solid(const TriangleMesh& mesh, double expected_volume, double tolerance, const std::string& what) {
  SCOPED_TRACE(what);
  const MeshReport r = report_mesh(mesh);
  EXPECT_GE(r.triangles, 4u);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 0u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.consistently_oriented);
  ASSERT_TRUE(r.volume_mm3.has_value());
  EXPECT_GT(*r.volume_mm3, 0);
  EXPECT_NEAR(*r.volume_mm3 / expected_volume, 1.0, tolerance);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    ASSERT_GT(face_area_normal(mesh, f).norm(), 1e-8) << "degenerate face " << f;
  }
}

double longest_edge(const TriangleMesh& mesh) {
  double longest = 0;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (mesh.vertices[f[k]] - mesh.vertices[f[(k + 1) % 3]]).norm());
  return longest;
}

TEST(Shapes, TrainingShapesAreGoodSolidsWithAnalyticVolume) {
  const auto shapes = training_shapes();
  ASSERT_EQ(shapes.size(), training_shape_names().size());
  ASSERT_GE(shapes.size(), 6u);
  std::set<std::string> names;
  for (const auto& shape : shapes) {
    names.insert(shape.name);
    EXPECT_FALSE(shape.description.empty());
    expect_good_solid(shape.mesh, shape.analytic_volume_mm3, 0.01, shape.name);
    // Centred on its bounding box and sized for the Baxter gripper: the narrowest extent is a
    // graspable width (25 … 55 mm), nothing is wider than the widest opening used (55 mm).
    const auto box = bounding_box(shape.mesh);
    EXPECT_LT(box.center().norm(), 1e-9) << shape.name;
    EXPECT_GE(box.sizes().minCoeff(), 25.0) << shape.name;
    EXPECT_LE(box.sizes().maxCoeff(), 55.0) << shape.name;
    // Smooth at fingertip scale: edges about 1 mm (at most twice max_edge_mm).
    EXPECT_LE(longest_edge(shape.mesh), 2.0) << shape.name;
  }
  EXPECT_EQ(names.size(), shapes.size()) << "names are unique";
  for (const char* expected : {"box", "cylinder", "sphere", "cone", "triangular_prism"}) {
    EXPECT_EQ(names.count(expected), 1u) << expected;
  }
}

TEST(Shapes, UnknownTrainingShapeListsValidNames) {
  try {
    (void)make_training_shape("dodecahedron");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("dodecahedron"), std::string::npos) << message;
    for (const auto& name : training_shape_names()) EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(Shapes, PrimitiveBuildersWithParameters) {
  expect_good_solid(make_box(3, 7, 11, 0.5), 3.0 * 7 * 11, 1e-9, "box");
  expect_good_solid(make_box(10, 10, 10, 20), 1000, 1e-9, "coarse box");
  expect_good_solid(make_cylinder(5, 2, 64, 0.5), pi * 25 * 2, 0.01, "cylinder");
  expect_good_solid(make_sphere(3, 48, 0.3), 4.0 / 3.0 * pi * 27, 0.01, "sphere");
  expect_good_solid(make_cone(4, 9, 64, 0.5), pi * 16 * 9 / 3, 0.01, "cone");
  expect_good_solid(make_regular_prism(5, 6, 8, 0.7), 8 * 0.25 * std::sqrt(5 * (5 + 2 * std::sqrt(5.0))) * 36, 1e-9,
                    "pentagonal prism");
  const std::vector<Eigen::Vector2d> quad = {{0, 0}, {12, 0}, {10, 5}, {1, 6}};
  const double quad_area = 0.5 * std::abs(0 * 0 - 12 * 0 + 12 * 5 - 10 * 0 + 10 * 6 - 1 * 5 + 1 * 0 - 0 * 6);
  expect_good_solid(make_prism(quad, 4, 0.8), quad_area * 4, 1e-9, "irregular prism");
}

TEST(Shapes, CurvedSurfacesAreSmooth) {
  // Every vertex of the sphere lies on it, and the chord error (sagitta of the longest edge) is
  // far below the 1 mm tolerance at fingertip scale.
  const double r = 22;
  const TriangleMesh sphere = make_sphere(r);
  for (const auto& v : sphere.vertices) EXPECT_NEAR(v.norm(), r, 1e-9);
  const double edge = longest_edge(sphere);
  EXPECT_LT(r - std::sqrt(r * r - edge * edge / 4), 0.05);
  // The cylinder rim has at least the requested number of segments.
  const TriangleMesh cylinder = make_cylinder(20, 50, 128, 5.0);
  std::size_t rim = 0;
  for (const auto& v : cylinder.vertices)
    rim += (std::abs(v.z() + 25) < 1e-9 && std::abs(v.head<2>().norm() - 20) < 1e-9);
  EXPECT_GE(rim, 128u);
}

TEST(Shapes, BadParametersThrow) {
  EXPECT_THROW_NAMING((void)make_box(0, 1, 1), InvalidInput, "box size x");
  EXPECT_THROW_NAMING((void)make_box(1, std::nan(""), 1), InvalidInput, "box size y");
  EXPECT_THROW_NAMING((void)make_cylinder(-1, 1), InvalidInput, "cylinder radius");
  EXPECT_THROW_NAMING((void)make_sphere(1, 2), InvalidInput, "segments must be at least 3");
  EXPECT_THROW_NAMING((void)make_cone(1, 1, 16, 0), InvalidInput, "max_edge_mm");
  EXPECT_THROW_NAMING((void)make_regular_prism(2, 1, 1), InvalidInput,
                      "prism: a regular polygon needs at least 3 sides");
  // Clockwise and non-convex polygons are rejected.
  EXPECT_THROW_NAMING((void)make_prism({{0, 0}, {0, 1}, {1, 0}}, 1), InvalidInput, "prism");
  EXPECT_THROW_NAMING((void)make_prism({{0, 0}, {4, 0}, {1, 1}, {0, 4}}, 1), InvalidInput, "prism");
}

}  // namespace
}  // namespace tipforge
