// The only CGAL translation unit of the solid module (CGAL takes minutes to compile): the
// corefinement booleans, the validation of a closed solid and the mesh-mesh intersection test.
//
// Kernel: Exact_predicates_inexact_constructions_kernel. Corefinement computes the intersection
// points with exact constructions internally and rounds them on output; the rounded result is
// checked for self-intersections like every other solid, so a rounding problem cannot go unseen.

#include "solid_internal.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_report.hpp"
#include "tipforge/solid/solid.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <unordered_map>

namespace tipforge {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using VertexIndex = Mesh::Vertex_index;
using FaceIndex = Mesh::Face_index;

/// Our mesh as a Surface_mesh; false (with the reason) when a face cannot be added because the
/// faces are not an oriented 2-manifold.
bool to_surface_mesh(const TriangleMesh& in, Mesh& out, std::string* why) {
  out.clear();
  out.reserve(static_cast<Mesh::size_type>(in.vertices.size()), static_cast<Mesh::size_type>(3 * in.faces.size()),
              static_cast<Mesh::size_type>(in.faces.size()));
  std::vector<VertexIndex> index;
  index.reserve(in.vertices.size());
  for (const auto& v : in.vertices) index.push_back(out.add_vertex(Point(v.x(), v.y(), v.z())));
  for (std::size_t f = 0; f < in.faces.size(); ++f) {
    const auto& t = in.faces[f];
    for (const int k : t) {
      if (k < 0 || static_cast<std::size_t>(k) >= in.vertices.size()) {
        if (why) *why = "face " + std::to_string(f) + " indexes a missing vertex";
        return false;
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      if (why) *why = "face " + std::to_string(f) + " repeats a vertex";
      return false;
    }
    const FaceIndex added = out.add_face(index[static_cast<std::size_t>(t[0])], index[static_cast<std::size_t>(t[1])],
                                         index[static_cast<std::size_t>(t[2])]);
    if (added == Mesh::null_face()) {
      if (why) *why = "face " + std::to_string(f) + " makes an edge or vertex non-manifold or flips orientation";
      return false;
    }
  }
  return true;
}

// Vertices are numbered in the order the faces first use them: the corefinement's vertex order
// varies from run to run while its face order does not, so this keeps the 3MF files reproducible.
TriangleMesh from_surface_mesh(const Mesh& in) {
  TriangleMesh out;
  std::unordered_map<std::uint32_t, int> index;
  index.reserve(in.number_of_vertices());
  const auto number = [&](VertexIndex v) {
    const auto [it, added] = index.emplace(static_cast<std::uint32_t>(v), static_cast<int>(out.vertices.size()));
    if (added) {
      const Point& p = in.point(v);
      out.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    return it->second;
  };
  out.faces.reserve(in.number_of_faces());
  for (const FaceIndex f : in.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (const VertexIndex v : CGAL::vertices_around_face(in.halfedge(f), in)) {
      if (k < 3) t[static_cast<std::size_t>(k)] = number(v);
      ++k;
    }
    if (k != 3) throw SolverError("solid: a boolean produced a face with " + std::to_string(k) + " vertices");
    out.faces.push_back(t);
  }
  for (const VertexIndex v : in.vertices()) (void)number(v);  // isolated vertices last
  return out;
}

Mesh checked_input(const TriangleMesh& mesh, const char* what) {
  Mesh out;
  std::string why;
  if (!to_surface_mesh(mesh, out, &why) || !CGAL::is_closed(out)) {
    throw SolverError(std::string("solid: the ") + what + " mesh is not a closed 2-manifold (" +
                      (why.empty() ? "open boundary" : why) + ")");
  }
  return out;
}

/// out = a op b, where op is one of the corefinement booleans; a and b are copied (corefinement
/// refines its inputs).
Mesh boolean(const Mesh& a_in, const Mesh& b_in, bool do_union, const char* what) {
  Mesh a = a_in;
  Mesh b = b_in;
  Mesh out;
  bool ok = false;
  try {
    const auto np = PMP::parameters::throw_on_self_intersection(true);
    ok = do_union ? PMP::corefine_and_compute_union(a, b, out, np, PMP::parameters::default_values())
                  : PMP::corefine_and_compute_difference(a, b, out, np, PMP::parameters::default_values());
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    const char* which = PMP::does_self_intersect(a_in)   ? " (the first)"
                        : PMP::does_self_intersect(b_in) ? " (the second)"
                                                         : "";
    throw SolverError(std::string("solid: ") + what + " failed: an input mesh intersects itself" + which);
  }
  if (!ok) throw SolverError(std::string("solid: ") + what + " failed: the result would not be a 2-manifold");
  return out;
}

std::string fixed(double v, int digits = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

namespace solid_detail {

TriangleMesh boolean_tip(const TriangleMesh& body, const TriangleMesh& slot, const TriangleMesh& pad,
                         const TriangleMesh& cut) {
  Mesh body_mesh = checked_input(body, "body");
  const Mesh slot_mesh = checked_input(slot, "slot");
  const Mesh pad_mesh = checked_input(pad, "pad block");
  if (!cut.faces.empty())
    body_mesh = boolean(body_mesh, checked_input(cut, "cut under the pad"), false, "body minus the cut under the pad");
  const Mesh mount = boolean(body_mesh, slot_mesh, false, "body minus slot");
  Mesh tip = boolean(mount, pad_mesh, true, "union of pad and body");
  tip.collect_garbage();
  return from_surface_mesh(tip);
}

TriangleMesh boolean_block_tip(const TriangleMesh& body, const std::vector<TriangleMesh>& boxes,
                               const std::vector<TriangleMesh>& holes, const TriangleMesh& pad,
                               double& body_volume_mm3) {
  Mesh mount = checked_input(body, "body");
  for (const TriangleMesh& box : boxes)
    mount = boolean(mount, checked_input(box, "mount box"), true, "union of the mount's boxes");
  for (const TriangleMesh& hole : holes)
    mount = boolean(mount, checked_input(hole, "hole"), false, "body minus a hole");
  body_volume_mm3 = CGAL::to_double(PMP::volume(mount));
  Mesh tip = boolean(mount, checked_input(pad, "pad block"), true, "union of pad and body");
  tip.collect_garbage();
  return from_surface_mesh(tip);
}

}  // namespace solid_detail

namespace {

using Checks = std::vector<ValidationCheck>;

bool add_check(Checks& checks, const std::string& name, bool passed, const std::string& detail) {
  checks.push_back({name, passed, detail});
  return passed;
}

/// Indices in range and finite coordinates, which every other check assumes.
bool add_index_check(const TriangleMesh& mesh, Checks& checks) {
  bool indices_ok = !mesh.faces.empty();
  std::string index_detail = mesh.faces.empty() ? "no faces" : "";
  for (std::size_t v = 0; v < mesh.vertices.size() && indices_ok; ++v) {
    if (!mesh.vertices[v].allFinite())
      indices_ok = false, index_detail = "vertex " + std::to_string(v) + " is not finite";
  }
  for (std::size_t f = 0; f < mesh.faces.size() && indices_ok; ++f) {
    for (const int k : mesh.faces[f]) {
      if (k < 0 || static_cast<std::size_t>(k) >= mesh.vertices.size()) {
        indices_ok = false, index_detail = "face " + std::to_string(f) + " indexes a missing vertex";
      }
    }
  }
  return add_check(checks, "triangle_mesh", indices_ok,
                   indices_ok ? std::to_string(mesh.faces.size()) + " triangles, " +
                                    std::to_string(mesh.vertices.size()) + " vertices"
                              : index_detail);
}

/// Closed, 2-manifold and consistently oriented; true when all three hold (then `sm` holds the
/// mesh).
bool add_topology_checks(const TriangleMesh& mesh, const MeshReport& report, Mesh& sm, Checks& checks) {
  std::string why;
  const bool converted = to_surface_mesh(mesh, sm, &why);
  const bool closed = report.boundary_edges == 0 && report.non_manifold_edges == 0 && converted && CGAL::is_closed(sm);
  add_check(checks, "closed", closed,
            std::to_string(report.boundary_edges) + " boundary edges" + (converted ? "" : "; " + why));
  const bool manifold = report.manifold && converted;
  add_check(checks, "2-manifold", manifold,
            std::to_string(report.non_manifold_edges) + " non-manifold edges, " +
                std::to_string(report.non_manifold_vertices) + " non-manifold vertices");
  add_check(checks, "consistently_oriented", report.consistently_oriented,
            report.consistently_oriented ? "every edge used once in each direction"
                                         : "some edge is used twice in one direction");
  return closed && manifold && report.consistently_oriented;
}

/// One volume component whose boundary is one shell (needs a mesh without self-intersections).
void add_shell_check(Mesh& sm, bool self_intersects, std::size_t components, Checks& checks) {
  if (self_intersects) {
    add_check(checks, "one_shell", false, "not checked: the mesh intersects itself");
    return;
  }
  auto volume_id = sm.add_property_map<FaceIndex, std::size_t>("f:tipforge_volume", 0).first;
  std::vector<PMP::Volume_error_code> errors;
  const std::size_t volumes = PMP::volume_connected_components(
      sm, volume_id, PMP::parameters::error_codes(std::ref(errors)).do_orientation_tests(true));
  bool error_free = true;
  for (const auto e : errors) error_free = error_free && e == PMP::VALID_VOLUME;
  add_check(checks, "one_shell", volumes == 1 && error_free && components == 1,
            std::to_string(volumes) + " volume components, " + std::to_string(components) + " boundary shells");
}

/// Degenerate faces, self-intersections, components, orientation, volume and shells of a closed
/// oriented 2-manifold; returns its volume, mm³.
double add_geometry_checks(Mesh& sm, const MeshReport& report, Checks& checks) {
  std::size_t degenerate = 0;
  for (const FaceIndex f : sm.faces()) {
    if (PMP::is_degenerate_triangle_face(f, sm)) ++degenerate;
  }
  add_check(checks, "no_degenerate_faces", degenerate == 0, std::to_string(degenerate) + " zero-area faces");
  const bool self_intersects = PMP::does_self_intersect(sm);
  add_check(checks, "no_self_intersections", !self_intersects,
            self_intersects ? "some faces intersect each other" : "no two faces intersect");
  auto face_cc = sm.add_property_map<FaceIndex, std::size_t>("f:tipforge_cc", 0).first;
  const std::size_t components = PMP::connected_components(sm, face_cc);
  add_check(checks, "one_component", components == 1 && report.components == 1,
            std::to_string(components) + " connected components");
  const double volume = CGAL::to_double(PMP::volume(sm));
  const bool outward = PMP::is_outward_oriented(sm) && volume > 0;
  add_check(checks, "outward_oriented", outward, outward ? "normals point out of the solid" : "normals point inward");
  add_check(checks, "positive_volume", volume > 0, fixed(volume, 1) + " mm³");
  add_shell_check(sm, self_intersects, components, checks);
  return volume;
}

}  // namespace

std::vector<ValidationCheck> validate_solid_mesh(const TriangleMesh& mesh, std::optional<double> expected_volume_mm3,
                                                 double volume_tolerance) {
  Checks checks;
  if (!add_index_check(mesh, checks)) return checks;
  const MeshReport report = report_mesh(mesh);
  Mesh sm;
  if (!add_topology_checks(mesh, report, sm, checks)) {
    add_check(checks, "outward_oriented", false, "not checked: the mesh is not a closed oriented 2-manifold");
    return checks;
  }
  const double volume = add_geometry_checks(sm, report, checks);
  if (expected_volume_mm3) {
    const double expected = *expected_volume_mm3;
    const double relative = expected != 0 ? std::abs(volume - expected) / std::abs(expected) : INFINITY;
    add_check(checks, "volume_matches_estimate", relative <= volume_tolerance,
              fixed(volume, 1) + " mm³ vs estimate " + fixed(expected, 1) + " mm³ (" + fixed(100 * relative, 3) +
                  " %, limit " + fixed(100 * volume_tolerance, 2) + " %)");
  }
  return checks;
}

namespace {
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

std::vector<Triangle> soup(const TriangleMesh& mesh, const char* name) {
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      throw InvalidInput(std::string("meshes_intersect: vertex ") + std::to_string(v) + " of mesh " + name +
                         " is not finite");
    }
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    Point p[3];
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.faces[f][static_cast<std::size_t>(k)];
      if (i < 0 || static_cast<std::size_t>(i) >= mesh.vertices.size()) {
        throw InvalidInput(std::string("meshes_intersect: face ") + std::to_string(f) + " of mesh " + name +
                           " indexes a missing vertex");
      }
      const Eigen::Vector3d& q = mesh.vertices[static_cast<std::size_t>(i)];
      p[k] = Point(q.x(), q.y(), q.z());
    }
    Triangle t(p[0], p[1], p[2]);
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  return triangles;
}

/// Whether `outer` (when it is a closed 2-manifold) contains the first vertex of `inner`.
bool contains_vertex(const TriangleMesh& outer, const TriangleMesh& inner) {
  if (inner.vertices.empty()) return false;
  Mesh sm;
  if (!to_surface_mesh(outer, sm, nullptr) || !CGAL::is_closed(sm) || sm.is_empty()) return false;
  const CGAL::Side_of_triangle_mesh<Mesh, Kernel> inside(sm);
  const Eigen::Vector3d& q = inner.vertices.front();
  return inside(Point(q.x(), q.y(), q.z())) != CGAL::ON_UNBOUNDED_SIDE;
}
}  // namespace

bool meshes_intersect(const TriangleMesh& a, const TriangleMesh& b) {
  const std::vector<Triangle> ta = soup(a, "a");
  const std::vector<Triangle> tb = soup(b, "b");
  if (ta.empty() || tb.empty()) return false;
  const std::vector<Triangle>& big = ta.size() >= tb.size() ? ta : tb;
  const std::vector<Triangle>& small = ta.size() >= tb.size() ? tb : ta;
  const Tree tree(big.begin(), big.end());
  for (const Triangle& t : small) {
    if (tree.do_intersect(t)) return true;
  }
  return contains_vertex(a, b) || contains_vertex(b, a);
}

}  // namespace tipforge
