// PlanTip builders (design.json surfaces, the flat baseline, printed STLs), the τ grid index and γ.

#include "tipforge/plan/plan_tip.hpp"

#include "plan_internal.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/geometry/kd_tree.hpp"
#include "tipforge/solid/solid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace tipforge {
namespace {

/// Row-major index of grid node (i, j) with `nx` nodes per row, computed in std::size_t.
std::size_t grid_index(int i, int j, int nx) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
}

/// `v` in the tip builders' messages: 5 significant digits.
std::string num(double v) {
  return format_number(v, 5);
}

void check_common(const PadSize& pad, double depth_mm, const PlanTipOptions& options) {
  if (!(std::isfinite(pad.width_mm) && pad.width_mm > 0 && std::isfinite(pad.length_mm) && pad.length_mm > 0)) {
    throw InvalidInput("plan tip: expected a positive pad size, got " + num(pad.width_mm) + " × " + num(pad.length_mm) +
                       " mm");
  }
  if (!(std::isfinite(depth_mm) && depth_mm > 0)) {
    throw InvalidInput("plan tip: depth_mm (the contact cuboid depth h) expected > 0, got " + num(depth_mm));
  }
  const double resolution = options.resolution_for(pad);
  if (!(std::isfinite(resolution) && resolution >= 0.01 && resolution <= 5)) {
    throw InvalidInput("plan tip: resolution_mm expected in [0.01, 5] mm, got " + num(resolution));
  }
  if (!(std::isfinite(options.print_resolution_mm) && resolution_in_range(options.print_resolution_mm))) {
    throw InvalidInput(std::string("plan tip: print_resolution_mm expected in ") + resolution_range_text + " mm, got " +
                       num(options.print_resolution_mm));
  }
}

/// Grid nodes of τ: the (u, v) grid of discretise_surface().
void set_grid(PlanTip& tip) {
  const double nu = std::ceil(tip.pad.width_mm / tip.resolution_mm - 1e-9);
  const double nv = std::ceil(tip.pad.length_mm / tip.resolution_mm - 1e-9);
  // Every candidate grasp walks the tip's samples: 7.5e5 of them (0.02 mm on a 15 × 20 mm pad) took
  // 71 s for the default search, 0.01 mm (3e6) several minutes (issue 17).
  if ((nu + 1) * (nv + 1) > 2.5e5) {
    throw InvalidInput("plan tip: resolution_mm (--resolution) = " + num(tip.resolution_mm) + " gives " +
                       num((nu + 1) * (nv + 1)) + " surface samples on the " + num(tip.pad.width_mm) + " × " +
                       num(tip.pad.length_mm) +
                       " mm pad, more than the limit of 250000; expected a coarser resolution");
  }
  tip.count_x = std::max(1, static_cast<int>(nu)) + 1;
  tip.count_y = std::max(1, static_cast<int>(nv)) + 1;
  tip.heights.assign(static_cast<std::size_t>(tip.count_x) * static_cast<std::size_t>(tip.count_y), 0.0);
}

double node_x(const PlanTip& tip, int i) {
  return i == tip.count_x - 1 ? 0.5 * tip.pad.width_mm
                              : -0.5 * tip.pad.width_mm + tip.pad.width_mm * i / (tip.count_x - 1);
}
double node_y(const PlanTip& tip, int j) {
  return j == tip.count_y - 1 ? 0.5 * tip.pad.length_mm
                              : -0.5 * tip.pad.length_mm + tip.pad.length_mm * j / (tip.count_y - 1);
}

/// F → T with the pad shift, flatness, the body's front face (at y = front_y in T) and the index:
/// everything but the heights and the body box.
void finish(PlanTip& tip, const MountTemplate& mount, double front_y) {
  tip.fingertip_to_tip = mount.fingertip_to_tip;
  tip.fingertip_to_tip.translation += mount.fingertip_to_tip.rotation.col(2) * tip.pad_shift_mm;
  const double lo = *std::min_element(tip.heights.begin(), tip.heights.end());
  const double hi = *std::max_element(tip.heights.begin(), tip.heights.end());
  tip.flat = lo == hi;
  // The front face in F: T's y of the front minus the reference's y (Z^F is T's +y).
  tip.body_front_z_mm = front_y - tip.fingertip_to_tip.translation.y();
  tip.index = std::make_shared<const TipSurfaceIndex>(tip);
}

/// H(x, y) of an STL along −Z^F from `above` at every τ node (border nodes 1 µm inward), in the
/// template's F; and at the pad's centre.
std::vector<double> stl_heights(const PlanTip& tip, const AabbTree& tree, const RigidTransform& f_to_t, double above,
                                const std::string& source, double& centre) {
  const Eigen::Vector3d down = -f_to_t.rotation.col(2);
  const auto height_under = [&](double x, double y) -> std::optional<double> {
    const std::optional<LineHit> hit = tree.first_hit(f_to_t.apply(Eigen::Vector3d(x, y, above)), down);
    if (!hit) return std::nullopt;
    return f_to_t.apply_inverse(hit->point).z();
  };
  constexpr double inset = 1e-3;
  std::vector<double> raw(tip.heights.size());
  for (int j = 0; j < tip.count_y; ++j) {
    const double y = std::clamp(node_y(tip, j), -0.5 * tip.pad.length_mm + inset, 0.5 * tip.pad.length_mm - inset);
    for (int i = 0; i < tip.count_x; ++i) {
      const double x = std::clamp(node_x(tip, i), -0.5 * tip.pad.width_mm + inset, 0.5 * tip.pad.width_mm - inset);
      const std::optional<double> h = height_under(x, y);
      if (!h) {
        throw InvalidInput("check: " + source + ": no pad surface under (x, y) = (" + num(x) + ", " + num(y) +
                           ") mm of the fingertip frame (expected the tip's pad to cover the " + num(tip.pad.width_mm) +
                           " × " + num(tip.pad.length_mm) +
                           " mm pad; give a smaller --pad, the right --mount or --tip-unit)");
      }
      raw[grid_index(i, j, tip.count_x)] = *h;
    }
  }
  const std::optional<double> h = height_under(0, 0);
  if (!h) throw InvalidInput("check: " + source + ": no pad surface under the pad's centre");
  centre = *h;
  return raw;
}

/// The body of an STL tip: the bounding box (in T) of its vertices clearly below the pad's lowest
/// point at z = lowest_pad in F; the part of the STL's box below that when there is none.
Eigen::AlignedBox3d stl_body(const TriangleMesh& stl, const RigidTransform& f_to_t, double lowest_pad) {
  const double limit_y = f_to_t.apply(Eigen::Vector3d(0, 0, lowest_pad)).y() - 0.05;
  Eigen::AlignedBox3d body;
  for (const Eigen::Vector3d& v : stl.vertices) {
    if (v.y() < limit_y) body.extend(v);
  }
  if (body.isEmpty()) {
    const Eigen::AlignedBox3d box = bounding_box(stl);
    body = Eigen::AlignedBox3d(Eigen::Vector3d(box.min().x(), box.min().y(), box.min().z()),
                               Eigen::Vector3d(box.max().x(), limit_y, box.max().z()));
  }
  return body;
}

MountGeometry checked_geometry(const MountTemplate& mount) {
  try {
    return mount_geometry(mount);
  } catch (const InvalidInput& e) {
    throw InvalidInput("plan tip: mount template " + mount.path.string() + ": " + e.what());
  }
}

}  // namespace

double default_tau_resolution(const PadSize& pad) {
  constexpr double base_mm = 0.5;
  constexpr double reference_area_mm2 = 15.0 * 20.0;  // Baxter's stock pad
  // Half the default object cloud spacing (1.5 mm) at most: each area point keeps nodes between it
  // and its neighbours in every direction.
  constexpr double coarsest_mm = 0.75;
  return std::min(coarsest_mm, base_mm * std::sqrt(std::max(1.0, pad.width_mm * pad.length_mm / reference_area_mm2)));
}

PlanTip plan_tip_from_printed_pad(const std::string& name, const PrintedPad& pad, double depth_mm,
                                  const MountTemplate& mount, const PlanTipOptions& options) {
  const BezierPatch& patch = pad.surface;
  check_common(patch.pad(), depth_mm, options);
  const MountGeometry geometry = checked_geometry(mount);
  PlanTip tip;
  tip.name = name;
  tip.source = "fitted surface of tip " + name;
  tip.pad = patch.pad();
  tip.depth_mm = depth_mm;
  tip.resolution_mm = options.resolution_for(tip.pad);
  set_grid(tip);
  // The solid stage's own rule, on the surface it prints: the shift, unsupported dips raised to the
  // wall, and the body's top under a pad that sinks into it (docs/mounts.md, step 2).
  const PadSurface printed{[&pad](double x, double y) { return pad.height_at(x, y); }, tip.pad.width_mm,
                           tip.pad.length_mm};
  const SolidPadPlacement where = solid_pad_placement(
      printed, mount, options.print_resolution_mm, [&pad](double x, double y) { return pad.support.contains(x, y); });
  for (int j = 0; j < tip.count_y; ++j) {
    for (int i = 0; i < tip.count_x; ++i) {
      const double x = node_x(tip, i);
      tip.heights[grid_index(i, j, tip.count_x)] = std::max(pad.height_at(x, node_y(tip, j)), where.lowest_at(x));
    }
  }
  tip.pad_shift_mm = where.pad_shift_mm;
  const double body_top = std::min(geometry.front_y, where.body_top_under_pad_y_mm);
  tip.body_box_tip = Eigen::AlignedBox3d(Eigen::Vector3d(geometry.min_x, geometry.back_y, geometry.bottom_z),
                                         Eigen::Vector3d(geometry.max_x, body_top, geometry.top_z));
  tip.support = std::make_shared<const PadSupport>(pad.support);
  finish(tip, mount, body_top);
  return tip;
}

PlanTip plan_tip_from_patch(const std::string& name, const BezierPatch& patch, double depth_mm,
                            const MountTemplate& mount, const PlanTipOptions& options) {
  check_common(patch.pad(), depth_mm, options);
  // The slab clamp is the printed pad of a whole-pad support with the range ±h/2.
  const PrintedPad slab = make_printed_pad(
      patch, PadSupport(patch.pad(), options.resolution_for(patch.pad()), -depth_mm / 2, depth_mm / 2));
  PlanTip tip = plan_tip_from_printed_pad(name, slab, depth_mm, mount, options);
  tip.support = nullptr;
  return tip;
}

PlanTip flat_plan_tip(const PadSize& pad, double depth_mm, const MountTemplate& mount, const PlanTipOptions& options) {
  PlanTip tip = plan_tip_from_patch("flat", BezierPatch(pad), depth_mm, mount, options);
  tip.source = "flat baseline";
  return tip;
}

PlanTip plan_tip_from_stl(const std::string& name, const std::string& source, const TriangleMesh& stl_as_written,
                          const MountTemplate& mount, const PadSize& pad, double depth_mm,
                          const StlPadReference& reference, const PlanTipOptions& options) {
  check_common(pad, depth_mm, options);
  // The solid stage writes tips in the maker's link frame (mount.link_frame); plan in T.
  const TriangleMesh stl = mesh_in_tip_frame(mount, stl_as_written);
  if (!std::isfinite(reference.offset_mm)) throw InvalidInput("check: " + source + ": the pad offset is not finite");
  (void)checked_geometry(mount);
  const AabbTree tree(stl);
  PlanTip tip;
  tip.name = name;
  tip.source = source;
  tip.pad = pad;
  tip.depth_mm = depth_mm;
  tip.resolution_mm = options.resolution_for(tip.pad);
  set_grid(tip);
  // Every ray starts above the whole mesh along Z^F.
  const RigidTransform& f_to_t = mount.fingertip_to_tip;
  const Eigen::AlignedBox3d box = bounding_box(stl);
  const double above =
      (box.max() - f_to_t.translation).dot(f_to_t.rotation.col(2)) + (box.max() - box.min()).norm() + 1.0;
  double centre = 0;
  const std::vector<double> raw = stl_heights(tip, tree, f_to_t, above, source, centre);
  tip.pad_shift_mm = reference.at_pad_centre ? centre : reference.offset_mm;
  const double half = depth_mm / 2;
  for (std::size_t k = 0; k < raw.size(); ++k) tip.heights[k] = std::clamp(raw[k] - tip.pad_shift_mm, -half, half);
  tip.body_box_tip = stl_body(stl, f_to_t, *std::min_element(raw.begin(), raw.end()));
  finish(tip, mount, tip.body_box_tip.max().y());
  return tip;
}

double PlanTip::height_at(double x, double y) const {
  if (heights.empty()) return 0.0;
  const double fx = std::clamp((x + 0.5 * pad.width_mm) / pad.width_mm, 0.0, 1.0) * (count_x - 1);
  const double fy = std::clamp((y + 0.5 * pad.length_mm) / pad.length_mm, 0.0, 1.0) * (count_y - 1);
  const int i = std::min(static_cast<int>(fx), std::max(0, count_x - 2));
  const int j = std::min(static_cast<int>(fy), std::max(0, count_y - 2));
  const double a = fx - i;
  const double b = fy - j;
  const auto at = [this](int ii, int jj) {
    return heights[grid_index(std::min(ii, count_x - 1), std::min(jj, count_y - 1), count_x)];
  };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
         a * b * at(i + 1, j + 1);
}

std::vector<Eigen::Vector3d> PlanTip::samples() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(heights.size());
  for (int j = 0; j < count_y; ++j) {
    for (int i = 0; i < count_x; ++i) {
      out.emplace_back(node_x(*this, i), node_y(*this, j), heights[grid_index(i, j, count_x)]);
    }
  }
  return out;
}

double PlanTip::min_height() const {
  return heights.empty() ? 0.0 : *std::min_element(heights.begin(), heights.end());
}

double PlanTip::max_height() const {
  return heights.empty() ? 0.0 : *std::max_element(heights.begin(), heights.end());
}

// ---------------------------------------------------------------------------------------------
// τ index

TipSurfaceIndex::TipSurfaceIndex(const PlanTip& tip) : nx(tip.count_x), ny(tip.count_y), z(tip.heights) {
  x0 = -0.5 * tip.pad.width_mm;
  y0 = -0.5 * tip.pad.length_mm;
  dx = nx > 1 ? tip.pad.width_mm / (nx - 1) : 1.0;
  dy = ny > 1 ? tip.pad.length_mm / (ny - 1) : 1.0;
  xs.resize(static_cast<std::size_t>(nx));
  ys.resize(static_cast<std::size_t>(ny));
  for (int i = 0; i < nx; ++i) xs[static_cast<std::size_t>(i)] = node_x(tip, i);
  for (int j = 0; j < ny; ++j) ys[static_cast<std::size_t>(j)] = node_y(tip, j);
  runs_x = (nx + block - 1) / block;
  run_min.assign(grid_index(0, ny, runs_x), std::numeric_limits<double>::infinity());
  run_max.assign(grid_index(0, ny, runs_x), -std::numeric_limits<double>::infinity());
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double h = z[grid_index(i, j, nx)];
      const auto b = grid_index(i / block, j, runs_x);
      run_min[b] = std::min(run_min[b], h);
      run_max[b] = std::max(run_max[b], h);
    }
  }
  const double lo = *std::min_element(z.begin(), z.end());
  const double hi = *std::max_element(z.begin(), z.end());
  flat = lo == hi;
  flat_z = lo;
  min_z = lo;
  max_z = hi;
  if (!flat) build_windows();
}

void TipSurfaceIndex::build_windows() {
  // Window l + 1 (half-size R + s, s ≤ R + 1) is the union of the four windows l centred s nodes
  // off diagonally (clamped to the grid, which still covers the clamped window): O(nodes) per level.
  const std::size_t n = z.size();
  window_half = {1};
  window_min.resize(n);
  window_max.resize(n);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
      for (int b = std::max(0, j - 1); b <= std::min(ny - 1, j + 1); ++b) {
        for (int a = std::max(0, i - 1); a <= std::min(nx - 1, i + 1); ++a) {
          lo = std::min(lo, z[grid_index(a, b, nx)]);
          hi = std::max(hi, z[grid_index(a, b, nx)]);
        }
      }
      window_min[grid_index(i, j, nx)] = lo;
      window_max[grid_index(i, j, nx)] = hi;
    }
  }
  while (window_half.back() < std::max(nx, ny)) {
    const int r = window_half.back();
    const int s = r < 4 ? 1 : r / 2;  // 1, 2, 3, 4, 6, 8, 12, 16, 24, … nodes
    const std::size_t last = (window_half.size() - 1) * n;
    window_half.push_back(r + s);
    window_min.resize(window_min.size() + n);
    window_max.resize(window_max.size() + n);
    const std::size_t next = last + n;
    for (int j = 0; j < ny; ++j) {
      const int jy[] = {std::max(0, j - s), std::min(ny - 1, j + s)};
      for (int i = 0; i < nx; ++i) {
        const int ix[] = {std::max(0, i - s), std::min(nx - 1, i + s)};
        double lo = std::numeric_limits<double>::infinity();
        double hi = -lo;
        for (const int b : jy) {
          for (const int a : ix) {
            lo = std::min(lo, window_min[last + grid_index(a, b, nx)]);
            hi = std::max(hi, window_max[last + grid_index(a, b, nx)]);
          }
        }
        window_min[next + grid_index(i, j, nx)] = lo;
        window_max[next + grid_index(i, j, nx)] = hi;
      }
    }
  }
}

std::size_t TipSurfaceIndex::under_index(double px, double py) const {
  const int i = plan_detail::nearest_node((px - x0) / dx, nx);
  const int j = plan_detail::nearest_node((py - y0) / dy, ny);
  return grid_index(i, j, nx);
}

double TipSurfaceIndex::gap_floor(double px, double py, double pz, std::size_t under) const {
  const auto n = static_cast<std::size_t>(nx);
  return gap_floor(px, py, pz, static_cast<int>(under % n), static_cast<int>(under / n));
}

double TipSurfaceIndex::gap_floor(double px, double py, double pz, int i, int j) const {
  if (window_half.empty()) return 0.0;
  const std::size_t under = grid_index(i, j, nx);
  const double ex = xs[static_cast<std::size_t>(i)] - px;
  const double ey = ys[static_cast<std::size_t>(j)] - py;
  const double ez = z[under] - pz;
  // The nearest node n has |p − n| ≤ |p − u| = reach, so |x_n − x_u| ≤ reach + |x_p − x_u| (and
  // in y): the window of that many nodes around u holds it. The small slack covers rounding.
  const double reach = std::sqrt(ex * ex + ey * ey + ez * ez);
  const double need = std::max((reach + std::abs(ex)) / dx, (reach + std::abs(ey)) / dy) * (1 + 1e-9) + 1e-9;
  double lo = min_z;
  double hi = max_z;
  for (std::size_t l = 0; l < window_half.size(); ++l) {
    if (window_half[l] >= need) {
      lo = window_min[l * z.size() + under];
      hi = window_max[l * z.size() + under];
      break;
    }
  }
  // p_z − hi rounds no lower than p_z − z_n does for any z_n ≤ hi (rounding is monotone).
  return pz < lo ? lo - pz : pz > hi ? pz - hi : 0.0;
}

std::size_t TipSurfaceIndex::nearest_index(double px, double py, double pz) const {
  // Rows outward from the x-y nearest node; in each row, runs of `block` nodes outward from it.
  // A run is skipped when its lower bound (x-y distance to its nearest node plus the z distance to
  // its height range) exceeds the best so far, and the scan of a row (of the rows) stops once the
  // x-y distance alone does: adding ez² never lowers the sum, so only the disc of nodes that can be
  // nearer is searched. The margin keeps every node that could tie (ties go to the lowest index,
  // whatever the visiting order).
  const int i0 = plan_detail::nearest_node((px - x0) / dx, nx);
  const int j0 = plan_detail::nearest_node((py - y0) / dy, ny);
  constexpr double margin = 1.0 + 1e-12;
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_index = 0;
  const auto beyond = [&](double bound) { return bound > best * margin; };
  const auto run = [&](int j, double ey2, int r) {  // false: this run and every later one in its direction are beyond
    const int lo = r * block;
    const int hi = std::min(nx - 1, lo + block - 1);
    const double gx = px < xs[static_cast<std::size_t>(lo)]   ? xs[static_cast<std::size_t>(lo)] - px
                      : px > xs[static_cast<std::size_t>(hi)] ? px - xs[static_cast<std::size_t>(hi)]
                                                              : 0.0;
    const double planar = gx * gx + ey2;
    if (beyond(planar)) return false;
    const std::size_t b = grid_index(r, j, runs_x);
    const double gz = pz < run_min[b] ? run_min[b] - pz : pz > run_max[b] ? pz - run_max[b] : 0.0;
    if (beyond(planar + gz * gz)) return true;
    const std::size_t base = grid_index(0, j, nx);
    for (int i = lo; i <= hi; ++i) {
      const double ex = xs[static_cast<std::size_t>(i)] - px;
      const std::size_t k = base + static_cast<std::size_t>(i);
      const double ez = z[k] - pz;
      const double d = ex * ex + ey2 + ez * ez;
      if (d < best || (d == best && k < best_index)) {
        best = d;
        best_index = k;
      }
    }
    return true;
  };
  const int r0 = i0 / block;
  const auto row = [&](int j) {  // false: the row is beyond
    const double ey = ys[static_cast<std::size_t>(j)] - py;
    const double ey2 = ey * ey;
    if (beyond(ey2)) return false;
    run(j, ey2, r0);
    for (int r = r0 + 1; r < runs_x && run(j, ey2, r); ++r) {
    }
    for (int r = r0 - 1; r >= 0 && run(j, ey2, r); --r) {
    }
    return true;
  };
  row(j0);
  for (int j = j0 + 1; j < ny && row(j); ++j) {
  }
  for (int j = j0 - 1; j >= 0 && row(j); --j) {
  }
  return best_index;
}

double TipSurfaceIndex::z_under(double px, double py) const {
  const int i = plan_detail::nearest_node((px - x0) / dx, nx);
  const int j = plan_detail::nearest_node((py - y0) / dy, ny);
  return z[grid_index(i, j, nx)];
}

double TipSurfaceIndex::nearest_z(double px, double py, double pz) const {
  if (flat) return flat_z;
  return z[nearest_index(px, py, pz)];
}

namespace plan_detail {

std::pair<double, double> pad_offset_bounds(const PlanTip& tip) {
  const double half = 0.5 * tip.depth_mm;
  // The index holds the height range: scanning the grid for it cost an eighth of a 2F-85 search.
  const double lowest = tip.index && !tip.heights.empty() ? tip.index->min_z : tip.min_height();
  const double highest = tip.index && !tip.heights.empty() ? tip.index->max_z : tip.max_height();
  return {std::max(-half, -half - highest), std::min(half, half - lowest)};
}

double pad_offset(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, PadPlacement placement,
                  double press_mm) {
  if (area.empty() || placement == PadPlacement::contact_point) return 0.0;
  // The mean over the points on the support only: off it the pad falls away from the object, and
  // those points' large r would press the designed part into the object. The lowest r is over
  // every point, since any part of the pad can touch first.
  double sum = 0;
  double supported_sum = 0;
  std::size_t supported = 0;
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : area) {
    const double r = p.z() - tip.height_at(p.x(), p.y());
    sum += r;
    lowest = std::min(lowest, r);
    if (tip.on_support(p.x(), p.y())) {
      supported_sum += r;
      ++supported;
    }
  }
  const double mean =
      supported > 0 ? supported_sum / static_cast<double>(supported) : sum / static_cast<double>(area.size());
  const double offset = std::min(lowest + press_mm, mean);
  const auto [lo, hi] = pad_offset_bounds(tip);
  return std::clamp(offset, lo, hi);
}

PlacedResiduals placed_residuals(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double offset) {
  PlacedResiduals out;
  std::vector<double> under;  // p_z − S(x_p, y_p) of the counted points
  under.reserve(area.size());
  for (const Eigen::Vector3d& p : area) {
    if (tip.on_support(p.x(), p.y())) under.push_back(p.z() - tip.height_at(p.x(), p.y()));
  }
  out.supported_points = under.size();
  if (under.empty()) {
    for (const Eigen::Vector3d& p : area) under.push_back(p.z() - tip.height_at(p.x(), p.y()));
  }
  if (under.empty()) return out;
  const auto n = static_cast<double>(under.size());
  double sum = 0;
  double mean = 0;
  for (const double u : under) {
    sum += (u - offset) * (u - offset);
    out.max_mm = std::max(out.max_mm, std::abs(u - offset));
    mean += u;
  }
  mean /= n;
  double spread = 0;
  for (const double u : under) spread += (u - mean) * (u - mean);
  out.rms_mm = std::sqrt(sum / n);
  out.shape_rms_mm = std::sqrt(spread / n);
  return out;
}

namespace {

/// Adds the squared z differences term(k) for k in `order` to a mean over n, stopping once the sum
/// exceeds limit·n (the mean is then a lower bound, exact = false).
template <class Order, class Term>
BoundedGamma bounded_mean(const Order& order, double n, double limit, Term&& term) {
  const double stop = limit * n;
  double sum = 0;
  for (const auto& k : order) {
    const double dz = term(k);
    sum += dz * dz;
    if (sum > stop) return BoundedGamma{sum / n, false};
  }
  return BoundedGamma{sum / n, true};
}

/// The terms of γ over an area with a limit, ready to be summed: each point's floor
/// (TipSurfaceIndex::gap_floor, no search), the summing order and the floors still to come.
struct AreaTerms {
  const TipSurfaceIndex* index = nullptr;
  const std::vector<Eigen::Vector3d>* area = nullptr;
  std::vector<std::pair<double, std::uint32_t>> order;  // (key, point): summed in this order
  std::vector<double> floors;                           // per point, the floor's square
  std::vector<double> gaps;                             // per point, |p_z − z of the node under p|
  std::vector<double> rest;                             // rest[i]: the floors of order[i …]
  double floor_sum = 0;                                 // over the points, in index order
  double n = 0;                                         // points

  /// Point order[i]'s term, (p_z − z of its nearest node)².
  [[nodiscard]] double term(std::size_t i) const {
    const Eigen::Vector3d& p = (*area)[order[i].second];
    const double dz = p.z() - index->nearest_z(p.x(), p.y(), p.z());
    return dz * dz;
  }
};

/// Fills `t` for an area against a curved tip's index: the floors in index order, then the order
/// (the points farthest from the node under them first: their terms are likely the largest, so a
/// hopeless candidate stops after few nearest-node searches; or by index when asked, then an exact
/// γ is the unlimited one to the bit) and the floors still to come along it. Floor-only proofs
/// need only floor_sum, so the order is built by `finish_terms`.
void prepare_terms(const TipSurfaceIndex& index, const std::vector<Eigen::Vector3d>& area, GammaOrder sum_order,
                   AreaTerms& t) {
  t.index = &index;
  t.area = &area;
  t.n = static_cast<double>(area.size());
  t.order.clear();
  t.floors.resize(area.size());
  t.gaps.resize(area.size());
  t.floor_sum = 0;
  for (std::size_t k = 0; k < area.size(); ++k) {
    const Eigen::Vector3d& p = area[k];
    const int i = plan_detail::nearest_node((p.x() - index.x0) / index.dx, index.nx);  // under_index's node
    const int j = plan_detail::nearest_node((p.y() - index.y0) / index.dy, index.ny);
    t.gaps[k] = std::abs(p.z() - index.z[grid_index(i, j, index.nx)]);
    t.order.emplace_back(sum_order == GammaOrder::index ? 0.0 : -t.gaps[k], static_cast<std::uint32_t>(k));
    const double g = index.gap_floor(p.x(), p.y(), p.z(), i, j);
    t.floors[k] = g * g;
    t.floor_sum += t.floors[k];
  }
}

/// The summing order: by index, or the farthest quarter first.
void sort_terms(GammaOrder sum_order, AreaTerms& t) {
  if (sum_order == GammaOrder::farthest_first) {
    const auto head = t.order.begin() + static_cast<std::ptrdiff_t>(t.order.size() / 4);
    std::nth_element(t.order.begin(), head, t.order.end());
  }
}

void finish_terms(GammaOrder sum_order, AreaTerms& t) {
  sort_terms(sum_order, t);
  t.rest.assign(t.order.size() + 1, 0.0);
  for (std::size_t i = t.order.size(); i-- > 0;) t.rest[i] = t.rest[i + 1] + t.floors[t.order[i].second];
}

/// The unlimited γ over an area (flat tips too): the plain sum in index order.
BoundedGamma plain_gamma_over_area(const TipSurfaceIndex& index, const std::vector<Eigen::Vector3d>& area,
                                   double limit) {
  const double n = static_cast<double>(area.size());
  double sum = 0;
  for (const Eigen::Vector3d& p : area) {
    const double dz = p.z() - index.nearest_z(p.x(), p.y(), p.z());
    sum += dz * dz;
  }
  return BoundedGamma{sum / n, !(sum > limit * n)};
}

/// γ as the mean over the area: each point's nearest τ node, stopped once the mean provably
/// exceeds `limit`.
BoundedGamma gamma_over_area(const TipSurfaceIndex& index, const std::vector<Eigen::Vector3d>& area, double limit,
                             GammaOrder sum_order) {
  if (!std::isfinite(limit) || index.flat) return plain_gamma_over_area(index, area, limit);
  // The floors' sum proves most hopeless candidates hopeless at once, and the floors of the terms
  // not yet summed stop the exact sum sooner. The exact sum runs in the same order as without
  // floors, so an exact γ is the same to the bit; the slack (far above the sums' rounding) keeps
  // every γ within the limit exact.
  thread_local AreaTerms t;
  prepare_terms(index, area, sum_order, t);
  const double stop = limit * t.n;
  const double slack = 1e-9 * std::abs(stop);
  if (t.floor_sum > stop + slack) return BoundedGamma{t.floor_sum / t.n, false};
  finish_terms(sum_order, t);
  double sum = 0;
  for (std::size_t i = 0; i < t.order.size(); ++i) {
    sum += t.term(i);
    if (sum > stop) return BoundedGamma{sum / t.n, false};
    if (sum + t.rest[i + 1] > stop + slack) return BoundedGamma{(sum + t.rest[i + 1]) / t.n, false};
  }
  return BoundedGamma{sum / t.n, true};
}

/// `area` moved by −δ along Z^F into `out`: τ + δ against C is τ against C − δ (z differences and
/// 3-D distances alike). Returns the area to use (`area` itself when δ = 0).
const std::vector<Eigen::Vector3d>& shifted_area(const std::vector<Eigen::Vector3d>& area, double offset,
                                                 std::vector<Eigen::Vector3d>& out) {
  if (offset == 0.0) return area;
  out.assign(area.begin(), area.end());
  for (Eigen::Vector3d& p : out) p.z() -= offset;
  return out;
}

/// γ as the mean over τ: each node's nearest area point.
BoundedGamma gamma_over_tau(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double limit) {
  const KdTree tree(area);
  const std::vector<Eigen::Vector3d> nodes = tip.samples();
  return bounded_mean(nodes, static_cast<double>(nodes.size()), limit,
                      [&](const Eigen::Vector3d& q) { return q.z() - area[tree.nearest(q).index].z(); });
}

/// One γ of a pair sum, its terms searched largest first (by the z gap to the node under each
/// point, a max-heap), each kept so that an exact γ is summed in its own order afterwards.
struct PairSide {
  AreaTerms* t = nullptr;
  std::vector<std::pair<double, std::uint32_t>> heap;  // (gap, point) not yet searched
  std::vector<double> terms;                           // per point, once searched
  double partial = 0;                                  // the searched terms' sum
  double floors_left = 0;                              // the floors of the others (rounded down to 0)

  void start(AreaTerms& terms_of) {
    t = &terms_of;
    heap.clear();
    for (std::size_t k = 0; k < t->gaps.size(); ++k) heap.emplace_back(t->gaps[k], static_cast<std::uint32_t>(k));
    std::make_heap(heap.begin(), heap.end());
    terms.assign(t->gaps.size(), 0.0);
    partial = 0;
    floors_left = t->floor_sum;
  }
  [[nodiscard]] bool done() const { return heap.empty(); }
  /// The next term's likely share of the mean.
  [[nodiscard]] double next_share() const { return heap.front().first * heap.front().first / t->n; }
  void search_next() {
    std::pop_heap(heap.begin(), heap.end());
    const std::uint32_t k = heap.back().second;
    heap.pop_back();
    const Eigen::Vector3d& p = (*t->area)[k];
    const double dz = p.z() - t->index->nearest_z(p.x(), p.y(), p.z());
    terms[k] = dz * dz;
    partial += terms[k];
    floors_left -= t->floors[k];
  }
  /// A lower bound of this γ (the subtractions' rounding lies far below the callers' slack).
  [[nodiscard]] double lower() const { return (partial + std::max(0.0, floors_left)) / t->n; }
  /// The sum of every term in the order gamma_bounded sums them. \pre done()
  [[nodiscard]] double ordered_sum(GammaOrder sum_order) const {
    sort_terms(sum_order, *t);
    double sum = 0;
    for (const auto& entry : t->order) sum += terms[entry.second];
    return sum;
  }
};

/// γ1 + γ2 of two prepared areas against `limit`. The terms are searched in the order that
/// rules a pair out soonest, largest likely share first over both γ, and the search stops once
/// the searched terms plus the floors of the others exceed the limit plus a slack far above the
/// sums' rounding (past it, two sequential gamma_bounded calls reject too). A pair that passes is
/// summed as those calls sum it and meets their final tests (the second against limit − γ1), so
/// the result is theirs to the bit.
double searched_pair_sum(AreaTerms& a, AreaTerms& b, double limit, GammaOrder sum_order) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double cap = limit + 1e-9 * std::abs(limit);
  if (a.floor_sum / a.n + b.floor_sum / b.n > cap) return inf;
  thread_local PairSide first;
  thread_local PairSide second;
  first.start(a);
  second.start(b);
  while (!first.done() || !second.done()) {
    PairSide& side = second.done() || (!first.done() && first.next_share() >= second.next_share()) ? first : second;
    side.search_next();
    if (first.lower() + second.lower() > cap) return inf;
  }
  const double sum_a = first.ordered_sum(sum_order);
  if (sum_a > limit * a.n) return inf;
  const double ga = sum_a / a.n;
  const double sum_b = second.ordered_sum(sum_order);
  if (sum_b > (limit - ga) * b.n) return inf;
  return ga + sum_b / b.n;
}

}  // namespace

BoundedGamma gamma_bounded(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double limit, double offset,
                           GammaOrder sum_order) {
  thread_local std::vector<Eigen::Vector3d> shifted;
  const std::vector<Eigen::Vector3d>& moved = shifted_area(area, offset, shifted);
  // The mean runs over the smaller set (equal sizes: over τ, the first argument).
  if (moved.size() < tip.sample_count()) return gamma_over_area(*tip.index, moved, limit, sum_order);
  return gamma_over_tau(tip, moved, limit);
}

double pair_gamma_bounded(const PlanTip& tip1, const std::vector<Eigen::Vector3d>& area1, double offset1,
                          const PlanTip& tip2, const std::vector<Eigen::Vector3d>& area2, double offset2, double limit,
                          GammaOrder sum_order) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto sequential = [&] {
    const BoundedGamma ga = gamma_bounded(tip1, area1, limit, offset1, sum_order);
    if (!ga.exact) return inf;
    const BoundedGamma gb = gamma_bounded(tip2, area2, limit - ga.value, offset2, sum_order);
    return gb.exact ? ga.value + gb.value : inf;
  };
  // Interleaved only where both sums are floored searches over the area (the usual case); flat
  // tips, no limit and γ over τ keep the sequential sums.
  const auto over_area = [](const PlanTip& tip, const std::vector<Eigen::Vector3d>& area) {
    return !area.empty() && area.size() < tip.sample_count() && !tip.index->flat;
  };
  if (!std::isfinite(limit) || !over_area(tip1, area1) || !over_area(tip2, area2)) return sequential();
  thread_local std::vector<Eigen::Vector3d> shifted1;
  thread_local std::vector<Eigen::Vector3d> shifted2;
  thread_local AreaTerms a;
  thread_local AreaTerms b;
  prepare_terms(*tip1.index, shifted_area(area1, offset1, shifted1), sum_order, a);
  prepare_terms(*tip2.index, shifted_area(area2, offset2, shifted2), sum_order, b);
  return searched_pair_sum(a, b, limit, sum_order);
}

double gamma(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double offset) {
  return gamma_bounded(tip, area, std::numeric_limits<double>::infinity(), offset).value;
}

}  // namespace plan_detail
}  // namespace tipforge
