// The only CGAL translation unit of the geometry module (CGAL takes minutes to compile).
#include "tipforge/geometry/aabb_tree.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_check.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

namespace tipforge {
namespace {

// Exact predicates: a line through a shared edge or vertex cannot slip between the triangles
// (with plain double predicates it can, and the crossing is lost).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Line = Kernel::Line_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Node = CGAL::AABB_node<Traits>;

Point to_cgal(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}
Eigen::Vector3d to_eigen(const Point& p) {
  return {p.x(), p.y(), p.z()};
}

/// Relative tolerance on t under which two hits are one crossing (shared edge or vertex).
constexpr double merge_relative_tolerance = 1e-9;

/// A line (or the part t ∈ [t_min, t_max] of it) cast through the tree. CGAL's own line/ray
/// queries test every node's box with interval arithmetic (rounding-mode switches), which made
/// them 3–5× slower than this plain double slab test on boxes inflated by `tolerance`; the
/// triangles themselves are still tested with CGAL's exact predicates.
struct LineQuery {
  Line line;
  Point p;  ///< two points of the line, for the exact orientation tests
  Point q;
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;                                ///< unit
  Eigen::Vector3d inverse;                                  ///< 1 / direction per axis (±inf for a zero component)
  double tolerance = 0;                                     ///< mm: box inflation and hit-merging distance along t
  double t_min = -std::numeric_limits<double>::infinity();  ///< hits must have t > t_min

  /// Entry parameter of the line into the inflated box within [lo, hi], or NaN for a miss.
  [[nodiscard]] double enter(const CGAL::Bbox_3& box, double lo, double hi) const {
    for (int axis = 0; axis < 3; ++axis) {
      const double box_min = box.min(axis) - tolerance;
      const double box_max = box.max(axis) + tolerance;
      if (direction[axis] == 0.0) {
        if (origin[axis] < box_min || origin[axis] > box_max) return std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      double t0 = (box_min - origin[axis]) * inverse[axis];
      double t1 = (box_max - origin[axis]) * inverse[axis];
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
      if (lo > hi) return std::numeric_limits<double>::quiet_NaN();
    }
    return lo;
  }
};

}  // namespace

struct AabbTree::Impl {
  std::vector<Triangle> triangles;  ///< non-degenerate faces only
  /// Mesh face index of each triangle; empty when no face was left out (then triangle k is face k).
  /// Normals are recomputed from the triangles on demand: memory is time here (page faults).
  std::vector<std::size_t> face_of;
  /// Triangle index of each mesh face (npos for a degenerate face); empty when face_of is.
  std::vector<std::size_t> triangle_of;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double scale = 1.0;  ///< bounding-box diagonal, mm (≥ 1 mm)
  Tree tree;

  explicit Impl(const TriangleMesh& mesh) {
    require_usable_mesh(mesh, "AabbTree");
    triangles.reserve(mesh.faces.size());
    bool skipped = false;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Eigen::Vector3d& a = mesh.corner(f, 0);
      const Eigen::Vector3d& b = mesh.corner(f, 1);
      const Eigen::Vector3d& c = mesh.corner(f, 2);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double twice_area = n.norm();
      // Degenerate faces have no area and no normal. The exact test settles near-zero cases only.
      const Triangle t(to_cgal(a), to_cgal(b), to_cgal(c));
      const bool degenerate =
          !(twice_area > 0.0) ||
          (twice_area < 1e-8 * std::max((b - a).squaredNorm(), (c - a).squaredNorm()) && t.is_degenerate());
      if (degenerate) {
        if (!skipped) {  // from now on triangle k is no longer face k
          face_of.resize(triangles.size());
          for (std::size_t k = 0; k < triangles.size(); ++k) face_of[k] = k;
          skipped = true;
        }
        continue;
      }
      triangles.push_back(t);
      if (skipped) face_of.push_back(f);
    }
    if (skipped) {
      triangle_of.assign(mesh.faces.size(), npos);
      for (std::size_t k = 0; k < face_of.size(); ++k) triangle_of[face_of[k]] = k;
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
    return merge_relative_tolerance * (scale + (origin - center).norm());
  }

  [[nodiscard]] LineQuery make_query(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
    LineQuery q;
    q.p = to_cgal(origin);
    q.q = to_cgal(origin + direction);
    q.line = Line(q.p, q.q);
    q.origin = origin;
    q.direction = direction;
    q.inverse = direction.cwiseInverse();
    q.tolerance = tolerance(origin);
    return q;
  }

  /// Mesh face index of triangle k.
  [[nodiscard]] std::size_t face(std::size_t k) const { return face_of.empty() ? k : face_of[k]; }

  /// Triangle index of mesh face f, or npos (a degenerate face, or no such face).
  [[nodiscard]] std::size_t triangle(std::size_t f) const {
    if (triangle_of.empty()) return f < triangles.size() ? f : npos;
    return f < triangle_of.size() ? triangle_of[f] : npos;
  }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  /// Unit outward normal of triangle k (same arithmetic as face_normal() on the mesh).
  [[nodiscard]] Eigen::Vector3d unit_normal(std::size_t k) const {
    const Eigen::Vector3d a = to_eigen(triangles[k].vertex(0));
    return (to_eigen(triangles[k].vertex(1)) - a).cross(to_eigen(triangles[k].vertex(2)) - a).normalized();
  }

  [[nodiscard]] LineHit make_hit(std::size_t k, const Eigen::Vector3d& point, double t) const {
    LineHit hit;
    hit.t = t;
    hit.point = point;
    hit.normal = unit_normal(k);
    hit.face = face(k);
    return hit;
  }

  /// Appends the hit(s) of the line with triangle k: one point, or both ends of the overlap when
  /// the line lies in the triangle's plane. The incidence test is exact (CGAL predicates).
  template <class Sink>
  void hits_with(const LineQuery& q, std::size_t k, Sink&& sink) const {
    // Exact incidence test: the line PQ meets the triangle iff the orientations of (P, Q, edge)
    // for its three edges agree in sign. An edge shared by two triangles is seen reversed from
    // each, with exactly the opposite sign, so a line through it meets one or both, never neither
    // (watertight). CGAL's statically filtered orientation is far cheaper than its interval-
    // filtered Line_3/Triangle_3 do_intersect.
    const Triangle& tri = triangles[k];
    const auto orientation = Kernel().orientation_3_object();
    const int s0 = static_cast<int>(orientation(q.p, q.q, tri.vertex(0), tri.vertex(1)));
    const int s1 = static_cast<int>(orientation(q.p, q.q, tri.vertex(1), tri.vertex(2)));
    const int s2 = static_cast<int>(orientation(q.p, q.q, tri.vertex(2), tri.vertex(0)));
    // A line lying in the triangle's plane touches it without crossing: no hit (on a closed mesh
    // the neighbouring faces report where the line enters and leaves).
    if (s0 == 0 && s1 == 0 && s2 == 0) return;
    if (!((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0))) return;
    const Eigen::Vector3d a = to_eigen(tri.vertex(0));
    const Eigen::Vector3d n = (to_eigen(tri.vertex(1)) - a).cross(to_eigen(tri.vertex(2)) - a);
    const double along = n.dot(q.direction);
    if (std::abs(along) > 1e-12 * n.norm()) {
      const double t = n.dot(a - q.origin) / along;
      sink(make_hit(k, q.origin + t * q.direction, t));
      return;
    }
    // Nearly parallel to the plane although not in it: let CGAL construct the point.
    const auto object = CGAL::intersection(q.line, tri);
    if (!object) return;
    if (const Point* p = boost::get<Point>(&*object)) {
      const Eigen::Vector3d e = to_eigen(*p);
      sink(make_hit(k, e, (e - q.origin).dot(q.direction)));
    }
  }

  [[nodiscard]] std::size_t index_of(const Primitive& primitive) const {
    return static_cast<std::size_t>(std::distance(triangles.cbegin(), primitive.id()));
  }

  /// CGAL traversal traits collecting every hit of an infinite line.
  class AllHits {
   public:
    AllHits(const Impl& impl, std::vector<LineHit>& hits) : impl_(impl), hits_(hits) {}

    [[nodiscard]] bool go_further() const { return true; }
    void intersection(const LineQuery& q, const Primitive& primitive) {
      impl_.hits_with(q, impl_.index_of(primitive), [&](const LineHit& h) { hits_.push_back(h); });
    }
    [[nodiscard]] bool do_intersect(const LineQuery& q, const Node& node) const {
      return !std::isnan(
          q.enter(node.bbox(), -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()));
    }

   private:
    const Impl& impl_;
    std::vector<LineHit>& hits_;
  };

  /// CGAL traversal traits keeping the first hit with t > t_min, visiting nearer boxes first and
  /// pruning boxes that start beyond the best hit so far. Hits within the tolerance of each other
  /// are one crossing: the lowest face index wins, as in line_intersections().
  class FirstHit {
   public:
    using Priority = double;

    explicit FirstHit(const Impl& impl) : impl_(impl) {}

    [[nodiscard]] bool go_further() const { return true; }
    void intersection(const LineQuery& q, const Primitive& primitive) {
      impl_.hits_with(q, impl_.index_of(primitive), [&](const LineHit& h) {
        if (!(h.t > q.t_min)) return;
        if (!best_ || h.t < best_->t - q.tolerance || (h.t <= best_->t + q.tolerance && h.face < best_->face)) {
          best_ = h;
          t_max_ = best_->t + q.tolerance;
        }
      });
    }
    [[nodiscard]] bool do_intersect(const LineQuery& q, const Node& node) const {
      return !std::isnan(q.enter(node.bbox(), q.t_min, t_max_));
    }
    [[nodiscard]] std::pair<bool, Priority> do_intersect_with_priority(const LineQuery& q, const Node& node) const {
      const double t = q.enter(node.bbox(), q.t_min, t_max_);
      return {!std::isnan(t), -t};
    }
    [[nodiscard]] const std::optional<LineHit>& best() const { return best_; }

   private:
    const Impl& impl_;
    std::optional<LineHit> best_;
    double t_max_ = std::numeric_limits<double>::infinity();
  };

  /// CGAL traversal traits for the closest point, visiting the nearer child box first and pruning
  /// boxes farther than the best point so far (plain double box distances). Each triangle's point
  /// is CGAL's own projection, kept by CGAL's rule (unless farther than the best), so the distance
  /// found is the one CGAL's closest_point() finds; only which of several equally close triangles
  /// is reported can differ. CGAL's own traversal visits children in a fixed order from a k-d tree
  /// hint (a nearest vertex), which on meshes of large triangles is far from the answer.
  class Closest {
   public:
    using Priority = double;

    Closest(const Impl& impl, const Point& query) : impl_(impl), query_(query), q_(to_eigen(query)) {}

    /// Starts from triangle k's own projection (a hint: e.g. the answer for a nearby query).
    void start_from(std::size_t k) { consider(k); }

    [[nodiscard]] bool go_further() const { return true; }
    void intersection(const Point&, const Primitive& primitive) { consider(impl_.index_of(primitive)); }
    [[nodiscard]] bool do_intersect(const Point&, const Node& node) const {
      return box_distance2(node.bbox()) <= best_d2_;
    }
    [[nodiscard]] std::pair<bool, Priority> do_intersect_with_priority(const Point&, const Node& node) const {
      const double d2 = box_distance2(node.bbox());
      return {d2 <= best_d2_, -d2};
    }
    [[nodiscard]] bool found() const { return best_k_ != npos; }
    [[nodiscard]] std::size_t best_triangle() const { return best_k_; }
    [[nodiscard]] const Point& best_point() const { return best_; }

   private:
    [[nodiscard]] double box_distance2(const CGAL::Bbox_3& box) const {
      double d2 = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const double below = box.min(axis) - q_[axis];
        const double above = q_[axis] - box.max(axis);
        const double d = std::max({below, above, 0.0});
        d2 += d * d;
      }
      return d2;
    }
    void consider(std::size_t k) {
      const Kernel kernel;
      const Point p = kernel.construct_projected_point_3_object()(impl_.triangles[k], query_);
      if (best_k_ != npos) {
        if (kernel.compare_distance_3_object()(query_, p, best_) == CGAL::LARGER) return;
        if (kernel.equal_3_object()(p, best_)) return;
      }
      best_ = p;
      best_k_ = k;
      best_d2_ = CGAL::squared_distance(query_, p);
    }

    const Impl& impl_;
    Point query_;
    Eigen::Vector3d q_;
    Point best_;
    std::size_t best_k_ = npos;
    double best_d2_ = std::numeric_limits<double>::infinity();
  };
};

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

AabbTree::AabbTree(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
AabbTree::~AabbTree() = default;
AabbTree::AabbTree(AabbTree&& other) noexcept = default;
AabbTree& AabbTree::operator=(AabbTree&& other) noexcept = default;

std::vector<LineHit> AabbTree::line_intersections(const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& direction) const {
  const Impl& impl = *impl_;
  const LineQuery query = impl.make_query(origin, checked_direction(origin, direction, "line_intersections"));
  std::vector<LineHit> hits;
  Impl::AllHits collector(impl, hits);
  impl.tree.traversal(query, collector);
  std::sort(hits.begin(), hits.end(),
            [](const LineHit& a, const LineHit& b) { return a.t < b.t || (a.t == b.t && a.face < b.face); });

  // One crossing through a shared edge or vertex hits several triangles at the same t: keep the
  // lowest face index of each cluster of hits closer than the tolerance to the cluster's first hit.
  std::vector<LineHit> merged;
  merged.reserve(hits.size());
  double cluster_start = 0.0;
  for (const LineHit& h : hits) {
    if (!merged.empty() && h.t - cluster_start <= query.tolerance) {
      if (h.face < merged.back().face) merged.back() = h;
      continue;
    }
    cluster_start = h.t;
    merged.push_back(h);
  }
  return merged;
}

std::optional<LineHit> AabbTree::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  const Impl& impl = *impl_;
  LineQuery query = impl.make_query(origin, checked_direction(origin, direction, "first_hit"));
  // t above the merge tolerance, so that a ray cast from a surface point does not hit its start.
  query.t_min = query.tolerance;
  Impl::FirstHit finder(impl);
  impl.tree.traversal_with_priority(query, finder);
  return finder.best();
}

ClosestPoint AabbTree::closest_point(const Eigen::Vector3d& query) const {
  if (!query.allFinite()) throw InvalidInput("AabbTree::closest_point: query point is not finite");
  const Impl& impl = *impl_;
  const auto found = impl.tree.closest_point_and_primitive(to_cgal(query));
  const auto k = static_cast<std::size_t>(std::distance(impl.triangles.cbegin(), found.second));
  ClosestPoint result;
  result.point = to_eigen(found.first);
  result.normal = impl.unit_normal(k);
  result.face = impl.face(k);
  result.distance = (query - result.point).norm();
  return result;
}

ClosestPoint AabbTree::closest_point(const Eigen::Vector3d& query, std::size_t hint_face) const {
  if (!query.allFinite()) throw InvalidInput("AabbTree::closest_point: query point is not finite");
  const Impl& impl = *impl_;
  Impl::Closest search(impl, to_cgal(query));
  const std::size_t hint = impl.triangle(hint_face);
  if (hint != Impl::npos) search.start_from(hint);
  impl.tree.traversal_with_priority(to_cgal(query), search);
  const std::size_t k = search.best_triangle();
  ClosestPoint result;
  result.point = to_eigen(search.best_point());
  result.normal = impl.unit_normal(k);
  result.face = impl.face(k);
  result.distance = (query - result.point).norm();
  return result;
}

}  // namespace tipforge
