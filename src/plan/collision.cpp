// CollisionMesh: oriented boxes against an object's triangles (uniform-grid broad phase, a
// separating-axis rejection on the box's face normals, libccd GJK / MPR narrow phase).

#include "tipforge/plan/collision.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_check.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace tipforge {
namespace {

struct CcdBox {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;  // columns: the box's local axes in the object frame
  Eigen::Vector3d half;
};

struct CcdTriangle {
  std::array<Eigen::Vector3d, 3> v;
};

void box_support(const void* object, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* box = static_cast<const CcdBox*>(object);
  const Eigen::Vector3d d(dir->v[0], dir->v[1], dir->v[2]);
  Eigen::Vector3d p = box->centre;
  for (int k = 0; k < 3; ++k) {
    const double s = box->axes.col(k).dot(d) >= 0 ? 1.0 : -1.0;
    p += s * box->half[k] * box->axes.col(k);
  }
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
}

void box_centre(const void* object, ccd_vec3_t* out) {
  const auto* box = static_cast<const CcdBox*>(object);
  out->v[0] = box->centre.x();
  out->v[1] = box->centre.y();
  out->v[2] = box->centre.z();
}

void triangle_support(const void* object, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* tri = static_cast<const CcdTriangle*>(object);
  const Eigen::Vector3d d(dir->v[0], dir->v[1], dir->v[2]);
  std::size_t best = 0;
  double best_dot = tri->v[0].dot(d);
  for (std::size_t k = 1; k < 3; ++k) {
    const double dot = tri->v[k].dot(d);
    if (dot > best_dot) best_dot = dot, best = k;
  }
  out->v[0] = tri->v[best].x();
  out->v[1] = tri->v[best].y();
  out->v[2] = tri->v[best].z();
}

void triangle_centre(const void* object, ccd_vec3_t* out) {
  const auto* tri = static_cast<const CcdTriangle*>(object);
  const Eigen::Vector3d c = (tri->v[0] + tri->v[1] + tri->v[2]) / 3.0;
  out->v[0] = c.x();
  out->v[1] = c.y();
  out->v[2] = c.z();
}

ccd_t make_ccd() {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = box_support;
  ccd.support2 = triangle_support;
  ccd.center1 = box_centre;
  ccd.center2 = triangle_centre;
  ccd.max_iterations = 200;
  ccd.mpr_tolerance = 1e-6;
  ccd.epa_tolerance = 1e-6;
  return ccd;
}

}  // namespace

struct CollisionMesh::Impl {
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cell = 1;
  std::array<int, 3> cells{1, 1, 1};
  std::vector<std::uint32_t> start;  // CSR: cell c holds members[start[c] … start[c + 1])
  std::vector<std::uint32_t> members;

  [[nodiscard]] int cell_of(double v, int axis) const {
    const double f = std::floor((v - origin[axis]) / cell);
    return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(cells[static_cast<std::size_t>(axis)] - 1)));
  }
  [[nodiscard]] std::size_t flat(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(cells[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(cells[0]) +
           static_cast<std::size_t>(i);
  }
  /// Sum over the triangles of the cells their bounding boxes cover (what binning would store).
  [[nodiscard]] double bounding_box_cells() const {
    double total = 0;
    for (const auto& t : triangles) {
      const Eigen::Vector3d lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]);
      const Eigen::Vector3d hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
      double count = 1;
      for (int a = 0; a < 3; ++a) count *= cell_of(hi[a], a) - cell_of(lo[a], a) + 1;
      total += count;
    }
    return total;
  }
  /// Sets the cell size, counts and origin for `box`.
  void size_grid(const Eigen::AlignedBox3d& box);
  /// Fills start / members: each triangle in every cell its bounding box touches.
  void bin_triangles();
};

namespace {

/// The mesh's triangles (validated by core's mesh check) and their bounding box.
std::vector<std::array<Eigen::Vector3d, 3>> checked_triangles(const TriangleMesh& mesh, Eigen::AlignedBox3d& box) {
  require_usable_mesh(mesh, "collision", "a face of the object");
  if (mesh.faces.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw InvalidInput("collision: the object mesh has too many faces");
  }
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  triangles.reserve(mesh.faces.size());
  for (const auto& face : mesh.faces) {
    std::array<Eigen::Vector3d, 3> t;
    for (std::size_t c = 0; c < 3; ++c) {
      t[c] = mesh.vertices[static_cast<std::size_t>(face[c])];
      box.extend(t[c]);
    }
    triangles.push_back(t);
  }
  return triangles;
}

}  // namespace

void CollisionMesh::Impl::size_grid(const Eigen::AlignedBox3d& box) {
  // About two triangles per cell, at most 2e6 cells.
  const Eigen::Vector3d size = (box.max() - box.min()).cwiseMax(Eigen::Vector3d::Constant(1e-6));
  const double volume = size.prod();
  const double target = std::clamp(static_cast<double>(triangles.size()) / 2.0, 1.0, 2e6);
  cell = std::max(std::cbrt(volume / target), 1e-3 * size.maxCoeff());
  const auto count_cells = [&] {
    for (std::size_t a = 0; a < 3; ++a) {
      cells[a] = std::max(1, static_cast<int>(std::ceil(size[static_cast<Eigen::Index>(a)] / cell)));
    }
  };
  count_cells();
  while (static_cast<double>(cells[0]) * cells[1] * cells[2] > 2e6) {
    cell *= 1.25;
    count_cells();
  }
  origin = box.min();
  // A triangle is binned into every cell of its bounding box, so long thin triangles (a closed cone
  // fan of 150,000 faces around one apex) each cover a large part of the grid: 2·10⁹ entries, 8 GB.
  // Coarsen until the entries, counted without binning, fit a budget linear in the faces.
  const double budget = 16.0 * static_cast<double>(triangles.size()) + 1e6;
  while (cells[0] * cells[1] * cells[2] > 1 && bounding_box_cells() > budget) {
    cell *= 1.5;
    count_cells();
  }
}

void CollisionMesh::Impl::bin_triangles() {
  const std::size_t cell_count = flat(cells[0] - 1, cells[1] - 1, cells[2] - 1) + 1;
  std::vector<std::uint32_t> counts(cell_count + 1, 0);
  const auto for_cells = [this](const std::array<Eigen::Vector3d, 3>& t, auto&& fn) {
    Eigen::Vector3d lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]);
    Eigen::Vector3d hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
    const int i0 = cell_of(lo.x(), 0), i1 = cell_of(hi.x(), 0);
    const int j0 = cell_of(lo.y(), 1), j1 = cell_of(hi.y(), 1);
    const int k0 = cell_of(lo.z(), 2), k1 = cell_of(hi.z(), 2);
    for (int k = k0; k <= k1; ++k) {
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) fn(flat(i, j, k));
      }
    }
  };
  for (const auto& t : triangles) for_cells(t, [&counts](std::size_t c) { ++counts[c + 1]; });
  for (std::size_t c = 0; c < cell_count; ++c) counts[c + 1] += counts[c];
  start = counts;
  members.resize(counts.back());
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (std::uint32_t f = 0; f < triangles.size(); ++f) {
    for_cells(triangles[f], [&](std::size_t c) { members[fill[c]++] = f; });
  }
}

CollisionMesh::CollisionMesh(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  Eigen::AlignedBox3d box;
  impl_->triangles = checked_triangles(mesh, box);
  impl_->size_grid(box);
  impl_->bin_triangles();
}

CollisionMesh::~CollisionMesh() = default;
CollisionMesh::CollisionMesh(CollisionMesh&& other) noexcept = default;
CollisionMesh& CollisionMesh::operator=(CollisionMesh&& other) noexcept = default;

std::size_t CollisionMesh::size() const {
  return impl_->triangles.size();
}

std::size_t CollisionMesh::grid_entries() const {
  return impl_->members.size();
}

namespace {

/// Whether a triangle (vertices in the box frame) is separated from a box of half extents `half`
/// along one of the box's axes.
bool separated_on_box_axes(const std::array<Eigen::Vector3d, 3>& local, const Eigen::Vector3d& half) {
  for (int a = 0; a < 3; ++a) {
    const double mn = std::min({local[0][a], local[1][a], local[2][a]});
    const double mx = std::max({local[0][a], local[1][a], local[2][a]});
    if (mn > half[a] || mx < -half[a]) return true;
  }
  return false;
}

/// The narrow phase of one box against the triangles of the grid cells it reaches.
class BoxQuery {
 public:
  BoxQuery(const OrientedBox& box, bool want_depth, std::size_t triangles)
      : box_(box),
        ccd_box_{box.pose.translation, box.pose.rotation, box.half_extents_mm},
        ccd_(make_ccd()),
        to_box_(box.pose.rotation.transpose()),
        want_depth_(want_depth),
        seen_(want_depth ? triangles : 0) {}

  /// Whether the box may reach the cell of centre `centre` and half side `half` (separating axes:
  /// the box's face normals).
  [[nodiscard]] bool reaches(const Eigen::Vector3d& centre, double half) const {
    const Eigen::Vector3d rel = to_box_ * (centre - box_.pose.translation);
    const Eigen::Vector3d cell_reach = to_box_.cwiseAbs() * Eigen::Vector3d::Constant(half);
    return (rel.cwiseAbs() - cell_reach).cwiseMax(0.0).cwiseQuotient(box_.half_extents_mm).maxCoeff() <= 1.0;
  }

  /// Tests triangle f; true when the query is answered (a hit without depth wanted).
  bool triangle(std::uint32_t f, const std::array<Eigen::Vector3d, 3>& t) {
    std::array<Eigen::Vector3d, 3> local;
    for (std::size_t c = 0; c < 3; ++c) local[c] = to_box_ * (t[c] - box_.pose.translation);
    if (separated_on_box_axes(local, box_.half_extents_mm)) return false;
    if (want_depth_) {
      if (seen_[f]) return false;  // already tested from another cell
      seen_[f] = true;
    }
    ++result_.triangles_tested;
    const CcdTriangle tri{{t[0], t[1], t[2]}};
    if (ccdGJKIntersect(&ccd_box_, &tri, &ccd_) == 0) return false;
    result_.intersects = true;
    if (!want_depth_) {
      result_.triangle = f;
      return true;
    }
    ccd_real_t depth = 0;
    ccd_vec3_t dir;
    ccd_vec3_t pos;
    if (ccdMPRPenetration(&ccd_box_, &tri, &ccd_, &depth, &dir, &pos) == 0 && depth > deepest_) {
      deepest_ = depth;
      result_.triangle = f;
    } else if (deepest_ < 0) {
      deepest_ = 0;
      result_.triangle = f;
    }
    return false;
  }

  /// The result so far.
  [[nodiscard]] BoxCollision result() const {
    BoxCollision out = result_;
    if (want_depth_) out.depth_mm = std::max(0.0, deepest_);
    return out;
  }

 private:
  const OrientedBox& box_;
  CcdBox ccd_box_;
  ccd_t ccd_;
  Eigen::Matrix3d to_box_;
  bool want_depth_;
  std::vector<bool> seen_;  // triangles already tested (depth only)
  BoxCollision result_;
  double deepest_ = -1;
};

}  // namespace

BoxCollision CollisionMesh::test(const OrientedBox& box, bool want_depth) const {
  if (!box.half_extents_mm.allFinite() || !(box.half_extents_mm.minCoeff() > 0) || !box.pose.translation.allFinite() ||
      !box.pose.rotation.allFinite()) {
    throw InvalidInput("collision: box '" + box.name + "' needs finite, positive extents and a finite pose");
  }
  const Impl& m = *impl_;
  // The box's bounding box in the object frame.
  const Eigen::Vector3d reach = box.pose.rotation.cwiseAbs() * box.half_extents_mm;
  const Eigen::Vector3d lo = box.pose.translation - reach;
  const Eigen::Vector3d hi = box.pose.translation + reach;
  const Eigen::Vector3d mesh_hi = m.origin + Eigen::Vector3d(m.cells[0], m.cells[1], m.cells[2]) * m.cell;
  if ((lo.array() > mesh_hi.array()).any() || (hi.array() < m.origin.array()).any()) return BoxCollision{};
  const int i0 = m.cell_of(lo.x(), 0), i1 = m.cell_of(hi.x(), 0);
  const int j0 = m.cell_of(lo.y(), 1), j1 = m.cell_of(hi.y(), 1);
  const int k0 = m.cell_of(lo.z(), 2), k1 = m.cell_of(hi.z(), 2);
  BoxQuery query(box, want_depth, m.triangles.size());
  for (int k = k0; k <= k1; ++k) {
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::size_t cell = m.flat(i, j, k);
        if (m.start[cell] == m.start[cell + 1]) continue;
        const Eigen::Vector3d centre = m.origin + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * m.cell;
        if (!query.reaches(centre, 0.5 * m.cell)) continue;
        for (std::uint32_t s = m.start[cell]; s < m.start[cell + 1]; ++s) {
          if (query.triangle(m.members[s], m.triangles[m.members[s]])) return query.result();
        }
      }
    }
  }
  return query.result();
}

}  // namespace tipforge
