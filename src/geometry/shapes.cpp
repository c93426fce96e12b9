#include "tipforge/geometry/shapes.hpp"

#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

namespace tipforge {
namespace {

void require_positive(double value, const char* what) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream s;
    s << "shape: " << what << " must be a positive finite number (mm), got " << value;
    throw InvalidInput(s.str());
  }
}

void require_segments(int segments) {
  if (segments < 3) throw InvalidInput("shape: segments must be at least 3, got " + std::to_string(segments));
}

int steps_for(double length, double max_edge) {
  return std::max(1, static_cast<int>(std::ceil(length / max_edge - 1e-9)));
}

int add_vertex(TriangleMesh& mesh, const Eigen::Vector3d& p) {
  mesh.vertices.push_back(p);
  return static_cast<int>(mesh.vertices.size() - 1);
}

/// A closed loop of vertices (or a single vertex: a pole or cap centre) with a parameter per
/// vertex, increasing from 0 within [0, period). Loops that are zipped together share the
/// parameterisation (same angle, or same polygon edge + fraction), so the strip between them is a
/// valid triangulation.
struct Loop {
  std::vector<int> ids;
  std::vector<double> params;
};

/// Triangulates the strip from loop `a` to loop `b`. With both loops counter-clockwise about +Z and
/// `b` following `a` along the profile (bottom centre → side → top centre), the triangles face
/// outward: their normal is (loop tangent) × (profile direction).
void zip(TriangleMesh& mesh, const Loop& a, const Loop& b, double period) {
  const std::size_t na = a.ids.size();
  const std::size_t nb = b.ids.size();
  std::size_t i = 0;
  std::size_t j = 0;
  if (na == 1) i = na;  // a single point never advances
  if (nb == 1) j = nb;
  const auto next_param = [period](const Loop& loop, std::size_t k) {
    return k + 1 < loop.ids.size() ? loop.params[k + 1] : period;
  };
  while (i < na || j < nb) {
    const bool advance_a = j >= nb || (i < na && next_param(a, i) <= next_param(b, j));
    if (advance_a) {
      mesh.faces.push_back({a.ids[i % na], a.ids[(i + 1) % na], b.ids[j % nb]});
      ++i;
    } else {
      mesh.faces.push_back({a.ids[i % na], b.ids[(j + 1) % nb], b.ids[j % nb]});
      ++j;
    }
  }
}

/// Solid of revolution about Z of the profile (r, z), which runs from a point on the axis (r = 0)
/// through r > 0 back to the axis. A ring of radius r gets max(6, 2πr/max_edge, segments·r/r_max)
/// vertices, so the widest ring has at least `segments`.
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile, int segments, double max_edge) {
  double r_max = 0;
  for (const auto& p : profile) r_max = std::max(r_max, p.x());
  TriangleMesh mesh;
  std::vector<Loop> loops;
  loops.reserve(profile.size());
  for (const auto& p : profile) {
    Loop loop;
    const double r = p.x();
    if (r <= 0) {
      loop.ids.push_back(add_vertex(mesh, Eigen::Vector3d(0, 0, p.y())));
      loop.params.push_back(0);
    } else {
      const int n = std::max({6, static_cast<int>(std::ceil(2 * pi * r / max_edge)),
                              static_cast<int>(std::ceil(segments * r / r_max - 1e-9))});
      for (int k = 0; k < n; ++k) {
        const double theta = 2 * pi * k / n;
        loop.ids.push_back(add_vertex(mesh, Eigen::Vector3d(r * std::cos(theta), r * std::sin(theta), p.y())));
        loop.params.push_back(static_cast<double>(k) / n);
      }
    }
    loops.push_back(std::move(loop));
  }
  for (std::size_t k = 0; k + 1 < loops.size(); ++k) zip(mesh, loops[k], loops[k + 1], 1.0);
  return mesh;
}

/// Appends the points of segment a → b split into steps of at most max_edge, without b.
void append_segment(std::vector<Eigen::Vector2d>& profile, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    double max_edge) {
  const int n = steps_for((b - a).norm(), max_edge);
  for (int k = 0; k < n; ++k) profile.push_back(a + (b - a) * (static_cast<double>(k) / n));
}

double polygon_area(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const auto& a = polygon[k];
    const auto& b = polygon[(k + 1) % polygon.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return twice / 2;
}

std::vector<Eigen::Vector2d> regular_polygon(int sides, double side) {
  const double circumradius = side / (2 * std::sin(pi / sides));
  std::vector<Eigen::Vector2d> polygon;
  const double start = -pi / 2 - pi / sides;  // first side parallel to X, at the bottom
  for (int k = 0; k < sides; ++k) {
    const double theta = start + 2 * pi * k / sides;
    polygon.emplace_back(circumradius * std::cos(theta), circumradius * std::sin(theta));
  }
  return polygon;
}

void centre_on_bounding_box(TriangleMesh& mesh) {
  const Eigen::Vector3d centre = bounding_box(mesh).center();
  for (auto& v : mesh.vertices) v -= centre;
}

}  // namespace

TriangleMesh make_box(double sx, double sy, double sz, double max_edge_mm) {
  require_positive(sx, "box size x");
  require_positive(sy, "box size y");
  require_positive(sz, "box size z");
  require_positive(max_edge_mm, "max_edge_mm");
  const std::array<double, 3> size = {sx, sy, sz};
  std::array<int, 3> n{};
  std::array<std::vector<double>, 3> coords;
  for (int a = 0; a < 3; ++a) {
    n[a] = steps_for(size[a], max_edge_mm);
    for (int k = 0; k <= n[a]; ++k) coords[a].push_back(-size[a] / 2 + size[a] * k / n[a]);
    coords[a].back() = size[a] / 2;
  }
  TriangleMesh mesh;
  std::map<std::array<int, 3>, int> index;  // lattice point → vertex, shared by adjacent faces
  const auto vertex = [&](const std::array<int, 3>& lattice) {
    auto [it, inserted] = index.emplace(lattice, 0);
    if (inserted) {
      it->second =
          add_vertex(mesh, Eigen::Vector3d(coords[0][lattice[0]], coords[1][lattice[1]], coords[2][lattice[2]]));
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3;  // (u, v, axis) is right-handed
    const int v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[u]; ++i) {
        for (int j = 0; j < n[v]; ++j) {
          std::array<std::array<int, 3>, 4> quad{};
          const int corner_u[4] = {i, i + 1, i + 1, i};
          const int corner_v[4] = {j, j, j + 1, j + 1};
          for (int c = 0; c < 4; ++c) {
            quad[c][axis] = side == 0 ? 0 : n[axis];
            quad[c][u] = corner_u[c];
            quad[c][v] = corner_v[c];
          }
          const int p0 = vertex(quad[0]), p1 = vertex(quad[1]), p2 = vertex(quad[2]), p3 = vertex(quad[3]);
          if (side == 1) {  // counter-clockwise seen from +axis
            mesh.faces.push_back({p0, p1, p2});
            mesh.faces.push_back({p0, p2, p3});
          } else {
            mesh.faces.push_back({p0, p2, p1});
            mesh.faces.push_back({p0, p3, p2});
          }
        }
      }
    }
  }
  return mesh;
}

TriangleMesh make_cylinder(double radius, double height, int segments, double max_edge_mm) {
  require_positive(radius, "cylinder radius");
  require_positive(height, "cylinder height");
  require_positive(max_edge_mm, "max_edge_mm");
  require_segments(segments);
  const double z0 = -height / 2, z1 = height / 2;
  std::vector<Eigen::Vector2d> profile;
  append_segment(profile, {0, z0}, {radius, z0}, max_edge_mm);
  append_segment(profile, {radius, z0}, {radius, z1}, max_edge_mm);
  append_segment(profile, {radius, z1}, {0, z1}, max_edge_mm);
  profile.emplace_back(0, z1);
  return revolve(profile, segments, max_edge_mm);
}

TriangleMesh make_sphere(double radius, int segments, double max_edge_mm) {
  require_positive(radius, "sphere radius");
  require_positive(max_edge_mm, "max_edge_mm");
  require_segments(segments);
  const int rings = std::max((segments + 1) / 2, steps_for(pi * radius, max_edge_mm));
  std::vector<Eigen::Vector2d> profile;
  profile.emplace_back(0, -radius);
  for (int k = 1; k < rings; ++k) {
    const double phi = -pi / 2 + pi * k / rings;
    profile.emplace_back(radius * std::cos(phi), radius * std::sin(phi));
  }
  profile.emplace_back(0, radius);
  return revolve(profile, segments, max_edge_mm);
}

TriangleMesh make_cone(double radius, double height, int segments, double max_edge_mm) {
  require_positive(radius, "cone radius");
  require_positive(height, "cone height");
  require_positive(max_edge_mm, "max_edge_mm");
  require_segments(segments);
  const double z0 = -height / 2, z1 = height / 2;
  std::vector<Eigen::Vector2d> profile;
  append_segment(profile, {0, z0}, {radius, z0}, max_edge_mm);
  append_segment(profile, {radius, z0}, {0, z1}, max_edge_mm);
  profile.emplace_back(0, z1);
  return revolve(profile, segments, max_edge_mm);
}

TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& polygon, double length, double max_edge_mm) {
  require_positive(length, "prism length");
  require_positive(max_edge_mm, "max_edge_mm");
  const std::size_t n = polygon.size();
  if (n < 3) throw InvalidInput("prism: the polygon needs at least 3 corners, got " + std::to_string(n));
  double scale = 0;
  for (const auto& c : polygon) {
    if (!c.allFinite()) throw InvalidInput("prism: polygon corners must be finite numbers (mm)");
    scale = std::max(scale, c.norm());
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d e0 = polygon[(k + 1) % n] - polygon[k];
    const Eigen::Vector2d e1 = polygon[(k + 2) % n] - polygon[(k + 1) % n];
    const double turn = e0.x() * e1.y() - e0.y() * e1.x();
    if (e0.norm() <= 1e-9 * std::max(1.0, scale) || !(turn > 1e-12 * std::max(1.0, scale * scale))) {
      throw InvalidInput(
          "prism: the polygon must be convex and counter-clockwise without repeated or collinear "
          "corners (corner " +
          std::to_string((k + 1) % n) + ")");
    }
  }
  // Area centroid: every cap loop is the boundary scaled about it, so the caps are star-shaped.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  const double area = polygon_area(polygon);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = polygon[k];
    const auto& b = polygon[(k + 1) % n];
    centroid += (a + b) * (a.x() * b.y() - a.y() * b.x());
  }
  centroid /= 6 * area;
  double reach = 0;
  for (const auto& c : polygon) reach = std::max(reach, (c - centroid).norm());

  TriangleMesh mesh;
  const auto make_loop = [&](double s, double z) {
    // Each polygon edge keeps its corners and is split into steps ≤ max_edge; parameter = edge + fraction.
    Loop loop;
    for (std::size_t e = 0; e < n; ++e) {
      const Eigen::Vector2d a = centroid + s * (polygon[e] - centroid);
      const Eigen::Vector2d b = centroid + s * (polygon[(e + 1) % n] - centroid);
      const int m = steps_for((b - a).norm(), max_edge_mm);
      for (int k = 0; k < m; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / m);
        loop.ids.push_back(add_vertex(mesh, Eigen::Vector3d(p.x(), p.y(), z)));
        loop.params.push_back(static_cast<double>(e) + static_cast<double>(k) / m);
      }
    }
    return loop;
  };
  const auto centre = [&](double z) {
    Loop loop;
    loop.ids.push_back(add_vertex(mesh, Eigen::Vector3d(centroid.x(), centroid.y(), z)));
    loop.params.push_back(0);
    return loop;
  };
  const double period = static_cast<double>(n);
  const double z0 = -length / 2, z1 = length / 2;
  const int cap_rings = steps_for(reach, max_edge_mm);
  const int side_rings = steps_for(length, max_edge_mm);

  // Profile order: bottom centre → out along the bottom cap → up the side → in along the top cap.
  std::vector<Loop> loops;
  loops.push_back(centre(z0));
  for (int k = 1; k <= cap_rings; ++k) loops.push_back(make_loop(static_cast<double>(k) / cap_rings, z0));
  for (int k = 1; k <= side_rings; ++k) loops.push_back(make_loop(1.0, z0 + length * k / side_rings));
  for (int k = cap_rings - 1; k >= 1; --k) loops.push_back(make_loop(static_cast<double>(k) / cap_rings, z1));
  loops.push_back(centre(z1));
  for (std::size_t k = 0; k + 1 < loops.size(); ++k) zip(mesh, loops[k], loops[k + 1], period);
  return mesh;
}

TriangleMesh make_regular_prism(int sides, double side_mm, double length, double max_edge_mm) {
  if (sides < 3) throw InvalidInput("prism: a regular polygon needs at least 3 sides, got " + std::to_string(sides));
  require_positive(side_mm, "prism side");
  return make_prism(regular_polygon(sides, side_mm), length, max_edge_mm);
}

namespace {

struct ShapeRecipe {
  const char* name;
  ExampleShape (*make)();
};

// Sizes: every grasp across a shape (between parallel faces, across a diameter, edge to face) is
// 25 … 55 mm wide, inside the Baxter electric gripper's opening (~20 … 60 mm, stroke 41.67 mm).
const ShapeRecipe recipes[] = {
    {"box",
     [] {
       return ExampleShape{"box", make_box(40, 30, 50), 40.0 * 30.0 * 50.0,
                           "box 40 x 30 x 50 mm: flat faces, 90-degree edges and corners"};
     }},
    {"cylinder",
     [] {
       return ExampleShape{"cylinder", make_cylinder(20, 50), pi * 20 * 20 * 50,
                           "cylinder radius 20 mm, height 50 mm: singly curved side, 90-degree circular rims"};
     }},
    {"sphere",
     [] {
       return ExampleShape{"sphere", make_sphere(22), 4.0 / 3.0 * pi * 22 * 22 * 22,
                           "sphere radius 22 mm: doubly curved surface"};
     }},
    {"cone",
     [] {
       return ExampleShape{"cone", make_cone(22, 45), pi * 22 * 22 * 45 / 3,
                           "cone base radius 22 mm, height 45 mm: tapered curved side, 64-degree base rim, apex"};
     }},
    {"triangular_prism",
     [] {
       return ExampleShape{"triangular_prism", make_regular_prism(3, 45, 50), std::sqrt(3.0) / 4 * 45 * 45 * 50,
                           "equilateral triangular prism, side 45 mm, length 50 mm: 60-degree edges"};
     }},
    {"hexagonal_prism",
     [] {
       const double side = 40 / std::sqrt(3.0);  // 40 mm across flats
       return ExampleShape{"hexagonal_prism", make_regular_prism(6, side, 50),
                           3 * std::sqrt(3.0) / 2 * side * side * 50,
                           "regular hexagonal prism, 40 mm across flats, length 50 mm: 120-degree edges"};
     }},
};

}  // namespace

std::vector<std::string> training_shape_names() {
  std::vector<std::string> names;
  for (const auto& recipe : recipes) names.emplace_back(recipe.name);
  return names;
}

ExampleShape make_training_shape(const std::string& name) {
  for (const auto& recipe : recipes) {
    if (name == recipe.name) {
      ExampleShape shape = recipe.make();
      centre_on_bounding_box(shape.mesh);
      return shape;
    }
  }
  std::string valid;
  for (const auto& recipe : recipes) valid += std::string(valid.empty() ? "" : ", ") + recipe.name;
  throw InvalidInput("shape '" + name + "': unknown training shape (expected one of " + valid + ")");
}

std::vector<ExampleShape> training_shapes() {
  std::vector<ExampleShape> shapes;
  for (const auto& name : training_shape_names()) shapes.push_back(make_training_shape(name));
  return shapes;
}

}  // namespace tipforge
