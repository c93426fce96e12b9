#include "tipforge/core/mesh_report.hpp"

#include <algorithm>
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

// A vertex is manifold when its incident faces form one fan: connected through edges that are
// shared by exactly two faces around it.
std::size_t count_non_manifold_vertices(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  // For each vertex, group its incident faces by shared edges (through another vertex).
  std::vector<std::vector<std::size_t>> roots(nv);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int v : mesh.faces[f]) roots[static_cast<std::size_t>(v)].push_back(f);
  std::size_t bad = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    auto& list = roots[v];
    if (list.size() < 2) continue;
    std::vector<std::size_t> local(list.size());
    std::iota(local.begin(), local.end(), 0);
    auto find = [&](std::size_t x) {
      while (local[x] != x) x = local[x] = local[local[x]];
      return x;
    };
    for (std::size_t a = 0; a < list.size(); ++a) {
      for (std::size_t b = a + 1; b < list.size(); ++b) {
        const auto& fa = mesh.faces[list[a]];
        const auto& fb = mesh.faces[list[b]];
        int shared = 0;
        for (int x : fa)
          for (int y : fb) shared += (x == y && x != static_cast<int>(v)) ? 1 : 0;
        if (shared > 0) local[find(a)] = find(b);
      }
    }
    std::size_t groups = 0;
    for (std::size_t a = 0; a < list.size(); ++a) groups += (find(a) == a) ? 1 : 0;
    if (groups > 1) ++bad;
  }
  return bad;
}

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
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::size_t incident = j - i;
    if (incident == 1) ++report.boundary_edges;
    if (incident > 2) ++report.non_manifold_edges;
    if (incident == 2 && edges[i].forward == edges[i + 1].forward) oriented = false;
    const std::size_t first_face = edges[i].face;
    for (auto e = edges.begin() + static_cast<std::ptrdiff_t>(i) + 1;
         e != edges.begin() + static_cast<std::ptrdiff_t>(j); ++e)
      components.unite(first_face, e->face);
    i = j;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (components.find(f) == f) ++report.components;

  report.non_manifold_vertices = count_non_manifold_vertices(mesh);
  report.manifold = report.non_manifold_edges == 0 && report.non_manifold_vertices == 0;
  report.closed = report.boundary_edges == 0 && report.non_manifold_edges == 0;
  report.consistently_oriented = oriented && report.non_manifold_edges == 0;
  report.area_mm2 = surface_area(mesh);
  if (report.closed && report.consistently_oriented) report.volume_mm3 = signed_volume(mesh);
  return report;
}

}  // namespace tipforge
