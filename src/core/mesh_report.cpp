#include "tipforge/core/mesh_report.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace tipforge {
namespace {

struct HalfEdge {
  int lo;
  int hi;
  bool forward;  // true when the face walks lo → hi
  std::uint32_t face;
  bool operator<(const HalfEdge& other) const {
    return lo != other.lo ? lo < other.lo : (hi != other.hi ? hi < other.hi : face < other.face);
  }
};

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

// A vertex is manifold when its incident faces form one fan: connected through the edges they
// share around it. Each face corner (face, vertex) is a set; the faces sharing an edge lo–hi join
// their lo corners and their hi corners. A vertex whose corners end in more than one set is not
// manifold. Linear in the mesh whatever the valence (the former pairwise test per vertex grew with
// the square of its valence: a cone of 150,000 faces around one apex took minutes).
class CornerFans {
 public:
  explicit CornerFans(const TriangleMesh& mesh) : mesh_(mesh), sets_(3 * mesh.faces.size()) {
    // A face repeating a vertex is one corner of it.
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const auto& t = mesh.faces[f];
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t b = a + 1; b < 3; ++b)
          if (t[a] == t[b]) sets_.unite(3 * f + a, 3 * f + b);
    }
  }

  /// Joins, at `v`, the corners of two faces that share an edge through `v`.
  void join(int v, std::size_t face_a, std::size_t face_b) { sets_.unite(corner(face_a, v), corner(face_b, v)); }

  [[nodiscard]] std::size_t count_non_manifold_vertices() {
    std::vector<std::size_t> first(mesh_.vertices.size(), SIZE_MAX);
    std::vector<char> bad(mesh_.vertices.size(), 0);
    for (std::size_t c = 0; c < sets_size(); ++c) {
      const auto v = static_cast<std::size_t>(mesh_.faces[c / 3][c % 3]);
      const std::size_t root = sets_.find(c);
      if (first[v] == SIZE_MAX) {
        first[v] = root;
      } else if (first[v] != root) {
        bad[v] = 1;
      }
    }
    return static_cast<std::size_t>(std::count(bad.begin(), bad.end(), 1));
  }

 private:
  [[nodiscard]] std::size_t corner(std::size_t face, int v) const {
    const auto& t = mesh_.faces[face];
    return 3 * face + (t[0] == v ? 0 : (t[1] == v ? 1 : 2));
  }
  [[nodiscard]] std::size_t sets_size() const { return 3 * mesh_.faces.size(); }

  const TriangleMesh& mesh_;
  DisjointSets sets_;
};

}  // namespace

MeshReport report_mesh(const TriangleMesh& mesh) {
  MeshReport report;
  report.vertices = mesh.vertices.size();
  report.triangles = mesh.faces.size();
  if (!mesh.vertices.empty()) {
    const auto box = bounding_box(mesh);
    report.bbox_min = box.min();
    report.bbox_max = box.max();
  }
  if (mesh.faces.empty()) return report;

  std::vector<HalfEdge> edges;
  edges.reserve(mesh.faces.size() * 3);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& tri = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int a = tri[static_cast<std::size_t>(k)];
      const int b = tri[static_cast<std::size_t>((k + 1) % 3)];
      edges.push_back({std::min(a, b), std::max(a, b), a < b, static_cast<std::uint32_t>(f)});
    }
  }
  std::sort(edges.begin(), edges.end());

  bool oriented = true;
  // Components are face-connected through shared edges (as CGAL's PMP::connected_components):
  // parts that only touch at a vertex, or whose seams are not stitched, count separately.
  DisjointSets components(mesh.faces.size());
  CornerFans fans(mesh);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::size_t incident = j - i;
    if (incident == 1) ++report.boundary_edges;
    if (incident > 2) ++report.non_manifold_edges;
    if (incident == 2 && edges[i].forward == edges[i + 1].forward) oriented = false;
    const std::size_t first_face = edges[i].face;
    for (auto e = edges.begin() + static_cast<std::ptrdiff_t>(i) + 1;
         e != edges.begin() + static_cast<std::ptrdiff_t>(j); ++e) {
      components.unite(first_face, e->face);
      if (e->lo == e->hi) continue;  // a degenerate edge v–v joins nothing around v
      fans.join(e->lo, first_face, e->face);
      fans.join(e->hi, first_face, e->face);
    }
    i = j;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (components.find(f) == f) ++report.components;

  report.non_manifold_vertices = fans.count_non_manifold_vertices();
  report.manifold = report.non_manifold_edges == 0 && report.non_manifold_vertices == 0;
  report.closed = report.boundary_edges == 0 && report.non_manifold_edges == 0;
  report.consistently_oriented = oriented && report.non_manifold_edges == 0;
  report.area_mm2 = surface_area(mesh);
  if (report.closed && report.consistently_oriented) report.volume_mm3 = signed_volume(mesh);
  return report;
}

}  // namespace tipforge
