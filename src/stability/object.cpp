// StabilityObject: closest points from the geometry module's AABB tree, signs from angle-weighted
// pseudo-normals (Bærentzen & Aanæs 2005, exact for a closed manifold mesh), contact normals at
// edges and vertices from the feature's normal cone, and the centre of mass.

#include "stability_internal.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/stability/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <utility>

namespace tipforge {

struct StabilityObject::Impl {
  explicit Impl(const TriangleMesh& m) : mesh(m), tree(m) {}
  TriangleMesh mesh;
  AabbTree tree;
  std::vector<Eigen::Vector3d> face_normals;   // unit, zero for degenerate faces
  std::vector<int> welded;                     // vertex → representative of its position
  std::vector<Eigen::Vector3d> vertex_pseudo;  // per representative vertex, unit
  std::vector<std::vector<int>> vertex_faces;  // per representative vertex
  /// A welded edge's first two faces (−1 none) and how many faces use it.
  struct Edge {
    std::array<int, 2> faces{-1, -1};
    int uses = 0;
  };
  // Hashed: a tree map here was most of the object's set-up, which runs before every plan's search.
  std::unordered_map<std::uint64_t, Edge> edges;  // welded edge (edge_key) → its faces
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  bool closed = false;
  std::string warning;
  double size = 1;

  [[nodiscard]] std::uint64_t edge_key(int face, int a, int b) const {
    const int va =
        welded[static_cast<std::size_t>(mesh.faces[static_cast<std::size_t>(face)][static_cast<std::size_t>(a)])];
    const int vb =
        welded[static_cast<std::size_t>(mesh.faces[static_cast<std::size_t>(face)][static_cast<std::size_t>(b)])];
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(va, vb))) << 32U) |
           static_cast<std::uint32_t>(std::max(va, vb));
  }
};

namespace {

struct PositionHash {
  std::size_t operator()(const Eigen::Vector3d& p) const {
    std::size_t h = 1469598103934665603ULL;
    for (int i = 0; i < 3; ++i) {
      std::uint64_t bits = 0;
      const double v = p[i] == 0.0 ? 0.0 : p[i];  // +0 and −0 weld
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 1099511628211ULL;
    }
    return h;
  }
};
struct PositionEqual {
  bool operator()(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const { return a == b; }
};

void weld_and_adjacency(StabilityObject::Impl& impl) {
  const TriangleMesh& mesh = impl.mesh;
  std::unordered_map<Eigen::Vector3d, int, PositionHash, PositionEqual> first;
  impl.welded.resize(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    impl.welded[v] = first.emplace(mesh.vertices[v], static_cast<int>(v)).first->second;
  }
  impl.face_normals.resize(mesh.faces.size());
  impl.edges.reserve(3 * mesh.faces.size() / 2 + 1);
  impl.vertex_pseudo.assign(mesh.vertices.size(), Eigen::Vector3d::Zero());
  impl.vertex_faces.assign(mesh.vertices.size(), {});
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    impl.face_normals[f] = face_normal(mesh, f);
    if (impl.face_normals[f].isZero()) continue;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& p = mesh.corner(f, c);
      const Eigen::Vector3d e1 = mesh.corner(f, (c + 1) % 3) - p;
      const Eigen::Vector3d e2 = mesh.corner(f, (c + 2) % 3) - p;
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      const auto v =
          static_cast<std::size_t>(impl.welded[static_cast<std::size_t>(mesh.faces[f][static_cast<std::size_t>(c)])]);
      impl.vertex_pseudo[v] += angle * impl.face_normals[f];
      impl.vertex_faces[v].push_back(static_cast<int>(f));
      const auto key = impl.edge_key(static_cast<int>(f), c, (c + 1) % 3);
      StabilityObject::Impl::Edge& edge = impl.edges[key];
      if (edge.faces[0] < 0) {
        edge.faces[0] = static_cast<int>(f);
      } else if (edge.faces[1] < 0) {
        edge.faces[1] = static_cast<int>(f);
      }
      ++edge.uses;
    }
  }
  for (Eigen::Vector3d& n : impl.vertex_pseudo) {
    if (n.norm() > 0) n.normalize();
  }
  impl.closed = !impl.edges.empty() &&
                std::all_of(impl.edges.begin(), impl.edges.end(), [](const auto& e) { return e.second.uses == 2; });
}

void compute_centre_of_mass(StabilityObject::Impl& impl) {
  const TriangleMesh& mesh = impl.mesh;
  double volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double area = 0;
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  // Tetrahedra from a point near the mesh keep the sums well conditioned far from the origin.
  const Eigen::Vector3d o = mesh.vertices.front();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - o;
    const Eigen::Vector3d b = mesh.corner(f, 1) - o;
    const Eigen::Vector3d c = mesh.corner(f, 2) - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
    const double s = 0.5 * (b - a).cross(c - a).norm();
    area += s;
    area_moment += s * (a + b + c) / 3.0;
  }
  if (impl.closed && volume > 0) {
    impl.com = o + moment / volume;
  } else {
    impl.com = o + area_moment / area;
    impl.warning = impl.closed ? "the mesh encloses no positive volume (inward-oriented?): the area centroid stands in "
                                 "for the centre of mass"
                               : "the mesh is open: the area centroid stands in for the centre of mass";
  }
  impl.size = 0.5 * bounding_box(mesh).diagonal().norm();
}

/// The unit vector in the cone {α·a + β·b, α, β ≥ 0} closest in angle to w (a, b unit).
Eigen::Vector3d clamp_to_arc(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& w) {
  const double ab = a.dot(b);
  const double det = 1 - ab * ab;
  if (det < 1e-12) return a;
  const double wa = w.dot(a);
  const double wb = w.dot(b);
  const double alpha = (wa - ab * wb) / det;  // projection of w onto span(a, b) = alpha·a + beta·b
  const double beta = (wb - ab * wa) / det;
  if (alpha >= 0 && beta >= 0) {
    const Eigen::Vector3d p = alpha * a + beta * b;
    if (p.norm() > 1e-12) return p.normalized();
  }
  return wa >= wb ? a : b;
}

}  // namespace

StabilityObject::StabilityObject(const TriangleMesh& mesh) {
  impl_ = std::make_unique<Impl>(mesh);  // the tree validates the mesh (faces, finite vertices)
  weld_and_adjacency(*impl_);
  compute_centre_of_mass(*impl_);
}

StabilityObject::~StabilityObject() = default;
StabilityObject::StabilityObject(StabilityObject&& other) noexcept = default;
StabilityObject& StabilityObject::operator=(StabilityObject&& other) noexcept = default;

Eigen::Vector3d StabilityObject::centre_of_mass() const {
  return impl_->com;
}
bool StabilityObject::closed() const {
  return impl_->closed;
}
const std::string& StabilityObject::warning() const {
  return impl_->warning;
}
double StabilityObject::size_mm() const {
  return impl_->size;
}

namespace {

/// Where on its face the closest point lies: the face interior, an edge (corners a, b) or a corner.
struct Feature {
  int kind = 0;  // 0 face, 1 edge, 2 vertex
  int a = 0;
  int b = 0;
};

Feature locate(const TriangleMesh& mesh, std::size_t face, const Eigen::Vector3d& p) {
  const Eigen::Vector3d& v0 = mesh.corner(face, 0);
  const Eigen::Vector3d e1 = mesh.corner(face, 1) - v0;
  const Eigen::Vector3d e2 = mesh.corner(face, 2) - v0;
  const Eigen::Vector3d d = p - v0;
  const double d11 = e1.dot(e1);
  const double d12 = e1.dot(e2);
  const double d22 = e2.dot(e2);
  const double den = d11 * d22 - d12 * d12;
  const double u = (d22 * e1.dot(d) - d12 * e2.dot(d)) / den;
  const double v = (d11 * e2.dot(d) - d12 * e1.dot(d)) / den;
  const std::array<double, 3> bary{1 - u - v, u, v};
  constexpr double eps = 1e-7;
  int zeros = 0;
  int zero_at = -1;
  int nonzero_at = -1;
  for (int i = 0; i < 3; ++i) {
    if (bary[static_cast<std::size_t>(i)] < eps) {
      ++zeros;
      zero_at = i;
    } else {
      nonzero_at = i;
    }
  }
  if (zeros == 0) return {0, 0, 0};
  if (zeros == 1) return {1, (zero_at + 1) % 3, (zero_at + 2) % 3};
  return {2, nonzero_at, nonzero_at};
}

}  // namespace

namespace stability_detail {

/// Sign normal and contact normal at the closest point `cp` for a pad normal `pad_normal`.
std::pair<Eigen::Vector3d, Eigen::Vector3d> feature_normals(const StabilityObject::Impl& impl, const ClosestPoint& cp,
                                                            const Eigen::Vector3d* pad_normal) {
  const Eigen::Vector3d& n_face = impl.face_normals[cp.face];
  const Feature feature = locate(impl.mesh, cp.face, cp.point);
  if (feature.kind == 0) return {n_face, n_face};
  const int f = static_cast<int>(cp.face);
  if (feature.kind == 1) {
    const auto it = impl.edges.find(impl.edge_key(f, feature.a, feature.b));
    const int other =
        it == impl.edges.end() ? -1 : (it->second.faces[0] == f ? it->second.faces[1] : it->second.faces[0]);
    if (other < 0 || it->second.uses != 2) return {n_face, n_face};
    const Eigen::Vector3d& n_other = impl.face_normals[static_cast<std::size_t>(other)];
    const Eigen::Vector3d sign = (n_face + n_other).norm() > 1e-12 ? (n_face + n_other).normalized() : n_face;
    if (pad_normal == nullptr) return {sign, sign};
    return {sign, clamp_to_arc(n_face, n_other, -*pad_normal)};
  }
  const auto v = static_cast<std::size_t>(
      impl.welded[static_cast<std::size_t>(impl.mesh.faces[cp.face][static_cast<std::size_t>(feature.a)])]);
  const Eigen::Vector3d sign = impl.vertex_pseudo[v].norm() > 0 ? impl.vertex_pseudo[v] : n_face;
  if (pad_normal == nullptr) return {sign, sign};
  // Best over the incident faces' normals and the arcs of their edges at this vertex.
  const Eigen::Vector3d w = -*pad_normal;
  Eigen::Vector3d best = n_face;
  double best_dot = w.dot(n_face);
  for (const int g : impl.vertex_faces[v]) {
    const Eigen::Vector3d& ng = impl.face_normals[static_cast<std::size_t>(g)];
    for (int c = 0; c < 3; ++c) {
      const int vc = impl.welded[static_cast<std::size_t>(
          impl.mesh.faces[static_cast<std::size_t>(g)][static_cast<std::size_t>(c)])];
      if (static_cast<std::size_t>(vc) != v) continue;
      for (const int other_corner : {(c + 1) % 3, (c + 2) % 3}) {
        const auto it = impl.edges.find(impl.edge_key(g, c, other_corner));
        if (it == impl.edges.end() || it->second.faces[1] < 0) continue;
        const int h = it->second.faces[0] == g ? it->second.faces[1] : it->second.faces[0];
        const Eigen::Vector3d candidate = clamp_to_arc(ng, impl.face_normals[static_cast<std::size_t>(h)], w);
        if (w.dot(candidate) > best_dot) {
          best_dot = w.dot(candidate);
          best = candidate;
        }
      }
    }
  }
  return {sign, best};
}

}  // namespace stability_detail

namespace stability_detail {

ClosestPoint closest_point(const StabilityObject& object, const Eigen::Vector3d& point, std::size_t hint_face) {
  return object.impl().tree.closest_point(point, hint_face);
}

namespace {
/// cp.distance, negative when `point` lies behind the surface by the feature's sign normal.
double signed_by(const Eigen::Vector3d& point, const ClosestPoint& cp, const Eigen::Vector3d& sign) {
  return (point - cp.point).dot(sign) < 0 ? -cp.distance : cp.distance;
}
}  // namespace

double signed_distance_from(const StabilityObject& object, const Eigen::Vector3d& point, const ClosestPoint& cp) {
  return signed_by(point, cp, feature_normals(object.impl(), cp, nullptr).first);
}

StabilityObject::Query query_from(const StabilityObject& object, const Eigen::Vector3d& point, const ClosestPoint& cp,
                                  const Eigen::Vector3d& pad_normal) {
  const auto [sign, normal] = feature_normals(object.impl(), cp, &pad_normal);
  StabilityObject::Query q;
  q.signed_distance_mm = signed_by(point, cp, sign);
  q.normal = normal;
  q.face = cp.face;
  return q;
}

}  // namespace stability_detail

StabilityObject::Query StabilityObject::query(const Eigen::Vector3d& point, const Eigen::Vector3d& pad_normal,
                                              std::size_t hint_face) const {
  return stability_detail::query_from(*this, point, impl_->tree.closest_point(point, hint_face), pad_normal);
}

double StabilityObject::signed_distance(const Eigen::Vector3d& point, std::size_t hint_face, std::size_t* face) const {
  const ClosestPoint cp = impl_->tree.closest_point(point, hint_face);
  if (face != nullptr) *face = cp.face;
  return stability_detail::signed_distance_from(*this, point, cp);
}

}  // namespace tipforge
