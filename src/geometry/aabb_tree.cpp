// The only CGAL translation unit of the geometry module (CGAL takes minutes to compile).
#include "tipforge/geometry/aabb_tree.hpp"

#include "tipforge/core/errors.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <utility>

namespace tipforge {
namespace {

// Exact predicates: a line through a shared edge or vertex cannot slip between the triangles
// (with plain double predicates it can, and the crossing is lost).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Segment = Kernel::Segment_3;
using Line = Kernel::Line_3;
using Ray = Kernel::Ray_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using LineIntersection = Tree::Intersection_and_primitive_id<Line>::Type;

Point to_cgal(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}
Eigen::Vector3d to_eigen(const Point& p) {
  return {p.x(), p.y(), p.z()};
}

/// Relative tolerance on t under which two hits are one crossing (shared edge or vertex).
constexpr double kMergeRelativeTolerance = 1e-9;

}  // namespace

struct AabbTree::Impl {
  std::vector<Triangle> triangles;       ///< non-degenerate faces only
  std::vector<std::size_t> face_of;      ///< mesh face index of each triangle
  std::vector<Eigen::Vector3d> normals;  ///< unit outward normal of each triangle
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double scale = 1.0;  ///< bounding-box diagonal, mm (≥ 1 mm)
  Tree tree;

  explicit Impl(const TriangleMesh& mesh) {
    if (mesh.faces.empty()) throw InvalidInput("AabbTree: the mesh has no face (expected at least one triangle)");
    const auto vertex_count = static_cast<long long>(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (!mesh.vertices[v].allFinite()) {
        throw InvalidInput("AabbTree: mesh vertex " + std::to_string(v) + " is not finite (expected finite mm)");
      }
    }
    triangles.reserve(mesh.faces.size());
    face_of.reserve(mesh.faces.size());
    normals.reserve(mesh.faces.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      for (const int index : mesh.faces[f]) {
        if (index < 0 || index >= vertex_count) {
          throw InvalidInput("AabbTree: face " + std::to_string(f) + " has vertex index " + std::to_string(index) +
                             " (expected 0.." + std::to_string(vertex_count - 1) + ")");
        }
      }
      const Eigen::Vector3d n = face_normal(mesh, f);
      if (n.isZero()) continue;  // degenerate: has no area and no normal, can only be hit on its edges
      const Triangle t(to_cgal(mesh.corner(f, 0)), to_cgal(mesh.corner(f, 1)), to_cgal(mesh.corner(f, 2)));
      if (t.is_degenerate()) continue;
      triangles.push_back(t);
      face_of.push_back(f);
      normals.push_back(n);
    }
    if (triangles.empty()) {
      throw InvalidInput("AabbTree: every face of the mesh is degenerate (expected a triangle of positive area)");
    }
    const Eigen::AlignedBox3d box = bounding_box(mesh);
    center = box.center();
    scale = std::max(1.0, box.diagonal().norm());
    tree.insert(triangles.cbegin(), triangles.cend());
    tree.build();  // eager: queries are const and may run concurrently
  }

  /// Tolerance on t for a line through `origin`: relative to the mesh size and to the origin's distance.
  [[nodiscard]] double tolerance(const Eigen::Vector3d& origin) const {
    return kMergeRelativeTolerance * (scale + (origin - center).norm());
  }

  [[nodiscard]] LineHit make_hit(const Point& p, TriangleIterator id, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& direction) const {
    const auto k = static_cast<std::size_t>(std::distance(triangles.cbegin(), id));
    LineHit hit;
    hit.point = to_eigen(p);
    hit.t = (hit.point - origin).dot(direction);
    hit.normal = normals[k];
    hit.face = face_of[k];
    return hit;
  }

  /// Appends the hit(s) of one intersection object: a point, or both ends of a segment when the
  /// line lies in the triangle's plane.
  template <class Object>
  void append_hits(const Object& object, TriangleIterator id, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& direction, std::vector<LineHit>& hits) const {
    if (const Point* p = boost::get<Point>(&object)) {
      hits.push_back(make_hit(*p, id, origin, direction));
    } else if (const Segment* s = boost::get<Segment>(&object)) {
      hits.push_back(make_hit(s->source(), id, origin, direction));
      hits.push_back(make_hit(s->target(), id, origin, direction));
    }
  }
};

AabbTree::AabbTree(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
AabbTree::~AabbTree() = default;
AabbTree::AabbTree(AabbTree&& other) noexcept = default;
AabbTree& AabbTree::operator=(AabbTree&& other) noexcept = default;

namespace {

Eigen::Vector3d checked_direction(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const char* what) {
  if (!origin.allFinite()) throw InvalidInput(std::string("AabbTree::") + what + ": origin is not finite");
  const double length = direction.norm();
  if (!std::isfinite(length) || !(length > 0.0)) {
    throw InvalidInput(std::string("AabbTree::") + what + ": direction must be a finite non-zero vector");
  }
  return direction / length;
}

}  // namespace

std::vector<LineHit> AabbTree::line_intersections(const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d d = checked_direction(origin, direction, "line_intersections");
  const Impl& impl = *impl_;
  std::vector<LineIntersection> raw;
  impl.tree.all_intersections(Line(to_cgal(origin), Vector(d.x(), d.y(), d.z())), std::back_inserter(raw));

  std::vector<LineHit> hits;
  hits.reserve(raw.size());
  for (const auto& r : raw) impl.append_hits(r.first, r.second, origin, d, hits);
  std::sort(hits.begin(), hits.end(),
            [](const LineHit& a, const LineHit& b) { return a.t < b.t || (a.t == b.t && a.face < b.face); });

  // One crossing through a shared edge or vertex hits several triangles at the same t: keep the
  // lowest face index of each cluster of hits closer than the tolerance to the cluster's first hit.
  const double tol = impl.tolerance(origin);
  std::vector<LineHit> merged;
  merged.reserve(hits.size());
  double cluster_start = 0.0;
  for (const LineHit& h : hits) {
    if (!merged.empty() && h.t - cluster_start <= tol) {
      if (h.face < merged.back().face) merged.back() = h;
      continue;
    }
    cluster_start = h.t;
    merged.push_back(h);
  }
  return merged;
}

std::optional<LineHit> AabbTree::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d d = checked_direction(origin, direction, "first_hit");
  const Impl& impl = *impl_;
  // Start the ray just past the origin so that a ray cast from a surface point does not hit it.
  const double tol = impl.tolerance(origin);
  const Eigen::Vector3d start = origin + tol * d;
  const auto found = impl.tree.first_intersection(Ray(to_cgal(start), Vector(d.x(), d.y(), d.z())));
  if (!found) return std::nullopt;
  std::vector<LineHit> hits;
  impl.append_hits(found->first, found->second, origin, d, hits);
  if (hits.empty()) return std::nullopt;
  return *std::min_element(hits.begin(), hits.end(), [](const LineHit& a, const LineHit& b) { return a.t < b.t; });
}

ClosestPoint AabbTree::closest_point(const Eigen::Vector3d& query) const {
  if (!query.allFinite()) throw InvalidInput("AabbTree::closest_point: query point is not finite");
  const Impl& impl = *impl_;
  const auto found = impl.tree.closest_point_and_primitive(to_cgal(query));
  const auto k = static_cast<std::size_t>(std::distance(impl.triangles.cbegin(), found.second));
  ClosestPoint result;
  result.point = to_eigen(found.first);
  result.normal = impl.normals[k];
  result.face = impl.face_of[k];
  result.distance = (query - result.point).norm();
  return result;
}

}  // namespace tipforge
