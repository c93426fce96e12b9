// build_fingertip_solid: pad block + mount body − slot, then validation (docs/architecture.md,
// "Solid" and "Mount"; construction documented in docs/mounts.md). The booleans are in cgal_solid.cpp.

#include "tipforge/solid/solid.hpp"

#include "solid_internal.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/stopwatch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace tipforge {
namespace {

std::string num(double v, int digits = 3) {
  return format_number(v, digits, NumberStyle::fixed);
}

std::string mount_name(const MountTemplate& mount) {
  return mount.path.empty() ? "mount '" + mount.name + "'" : mount.path.string();
}

/// S sampled on the pad grid: at the (nx+1)×(ny+1) nodes and at the nx×ny cell centres.
struct Samples {
  std::size_t nx = 0, ny = 0;
  double dx = 0, dy = 0, x0 = 0, y0 = 0;
  std::vector<double> node;             ///< S at node (i, j), index j·(nx+1) + i
  std::vector<double> cell_centre_s;    ///< S at the centre of cell (i, j), index j·nx + i
  std::vector<std::uint8_t> supported;  ///< 1 where S is data (PadSurface::supported), index as node
  double min = 0, max = 0;

  [[nodiscard]] double x(std::size_t i) const { return i == nx ? -x0 : x0 + dx * static_cast<double>(i); }
  [[nodiscard]] double y(std::size_t j) const { return j == ny ? -y0 : y0 + dy * static_cast<double>(j); }
  [[nodiscard]] double at(std::size_t i, std::size_t j) const { return node[j * (nx + 1) + i]; }
  [[nodiscard]] double& at(std::size_t i, std::size_t j) { return node[j * (nx + 1) + i]; }
};

double evaluate(const PadSurface& surface, double x, double y) {
  const double s = surface.height(x, y);
  if (!std::isfinite(s)) {
    throw InvalidInput("solid: the pad surface S(" + num(x) + ", " + num(y) + ") = " + std::to_string(s) +
                       " is not finite (expected a finite height in mm over the whole pad)");
  }
  return s;
}

// The print grid over the pad (no heights yet).
Samples pad_grid(const PadSurface& surface, double resolution) {
  Samples g;
  const double cells_x = std::ceil(surface.width_mm / resolution - 1e-9);
  const double cells_y = std::ceil(surface.length_mm / resolution - 1e-9);
  if (cells_x * cells_y > 4e6) {
    throw InvalidInput("solid: resolution_mm = " + num(resolution) + " gives " + num(cells_x * cells_y, 0) +
                       " grid cells over the " + num(surface.width_mm, 1) + " × " + num(surface.length_mm, 1) +
                       " mm pad (expected at most 4 million; use a coarser resolution)");
  }
  g.nx = std::max<std::size_t>(1, static_cast<std::size_t>(cells_x));
  g.ny = std::max<std::size_t>(1, static_cast<std::size_t>(cells_y));
  g.dx = surface.width_mm / static_cast<double>(g.nx);
  g.dy = surface.length_mm / static_cast<double>(g.ny);
  g.x0 = -surface.width_mm / 2;
  g.y0 = -surface.length_mm / 2;
  return g;
}

void update_range(Samples& g) {
  const auto [lo, hi] = std::minmax_element(g.node.begin(), g.node.end());
  g.min = *lo;
  g.max = *hi;
}

// S at every node of the grid, whether it is supported, and its range.
void sample_nodes(const PadSurface& surface, const PadSupportTest& supported, Samples& g) {
  g.node.resize((g.nx + 1) * (g.ny + 1));
  g.supported.assign(g.node.size(), 1);
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) {
      g.node[j * (g.nx + 1) + i] = evaluate(surface, g.x(i), g.y(j));
      if (supported && !supported(g.x(i), g.y(j))) g.supported[j * (g.nx + 1) + i] = 0;
    }
  }
  // No supported node at all: nothing to keep as measured, so every node counts.
  if (std::find(g.supported.begin(), g.supported.end(), std::uint8_t{1}) == g.supported.end()) {
    std::fill(g.supported.begin(), g.supported.end(), std::uint8_t{1});
  }
  update_range(g);
}

Samples sample(const PadSurface& surface, const PadSupportTest& supported, double resolution) {
  Samples g = pad_grid(surface, resolution);
  sample_nodes(surface, supported, g);
  g.cell_centre_s.resize(g.nx * g.ny);
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      g.cell_centre_s[j * g.nx + i] =
          evaluate(surface, g.x0 + g.dx * (static_cast<double>(i) + 0.5), g.y0 + g.dy * (static_cast<double>(j) + 0.5));
    }
  }
  return g;
}

/// Pad boundary coordinates closer than this to a body face plane are moved onto it (mm): faces
/// that are nearly but not exactly coplanar make corefinement round its result into slivers.
constexpr double snap_tolerance = 0.01;

double snap(double v, double a, double b) {
  if (std::abs(v - a) < snap_tolerance) return a;
  if (std::abs(v - b) < snap_tolerance) return b;
  return v;
}

/// The pad block in T: the triangulated surface (each cell split along the diagonal whose midpoint
/// is closer to S at the cell centre), vertical side walls and a floor at floor_ys[i] under node
/// column i (flat unless the pad sinks).
TriangleMesh pad_block(const Samples& g, const RigidTransform& f_to_t, const std::vector<double>& floor_ys,
                       const MountGeometry& body) {
  TriangleMesh mesh;
  const std::size_t row = g.nx + 1;
  const std::size_t n = row * (g.ny + 1);
  mesh.vertices.resize(2 * n);
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) {
      const std::size_t k = j * row + i;
      Eigen::Vector3d top = f_to_t.apply({g.x(i), g.y(j), g.at(i, j)});
      Eigen::Vector3d bottom = f_to_t.apply({g.x(i), g.y(j), floor_ys[i] - f_to_t.translation.y()});  // Z^F = +y
      for (Eigen::Vector3d* p : {&top, &bottom}) {
        p->x() = snap(p->x(), body.min_x, body.max_x);
        p->z() = snap(p->z(), body.bottom_z, body.top_z);
      }
      bottom.y() = floor_ys[i];
      mesh.vertices[k] = top;
      mesh.vertices[n + k] = bottom;
    }
  }
  auto id = [&](std::size_t i, std::size_t j) { return static_cast<int>(j * row + i); };
  const int off = static_cast<int>(n);
  mesh.faces.reserve(4 * g.nx * g.ny + 4 * (g.nx + g.ny));
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const double centre_s = g.cell_centre_s[j * g.nx + i];
      const double along_ac = 0.5 * (g.at(i, j) + g.at(i + 1, j + 1));
      const double along_bd = 0.5 * (g.at(i + 1, j) + g.at(i, j + 1));
      if (std::abs(along_ac - centre_s) <= std::abs(along_bd - centre_s)) {
        mesh.faces.push_back({a, b, c});
        mesh.faces.push_back({a, c, d});
      } else {
        mesh.faces.push_back({a, b, d});
        mesh.faces.push_back({b, c, d});
      }
      mesh.faces.push_back({a + off, c + off, b + off});  // floor, facing −Z^F
      mesh.faces.push_back({a + off, d + off, c + off});
    }
  }
  // Walls along the boundary, counter-clockwise seen from +Z^F.
  std::vector<int> loop;
  for (std::size_t i = 0; i < g.nx; ++i) loop.push_back(id(i, 0));
  for (std::size_t j = 0; j < g.ny; ++j) loop.push_back(id(g.nx, j));
  for (std::size_t i = g.nx; i > 0; --i) loop.push_back(id(i, g.ny));
  for (std::size_t j = g.ny; j > 0; --j) loop.push_back(id(0, j));
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const int a = loop[k];
    const int b = loop[(k + 1) % loop.size()];
    mesh.faces.push_back({a, a + off, b + off});
    mesh.faces.push_back({a, b + off, b});
  }
  return mesh;
}

/// ∫∫ over the pad of (S(x, y) + offset) dA by 3-point Gauss–Legendre on panels of about 0.5 mm,
/// independent of the print grid.
double integrate(const PadSurface& surface, double offset) {
  const std::size_t px = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(surface.width_mm / 0.45)));
  const std::size_t py = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(surface.length_mm / 0.45)));
  const double hx = surface.width_mm / static_cast<double>(px);
  const double hy = surface.length_mm / static_cast<double>(py);
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double total = 0;
  for (std::size_t j = 0; j < py; ++j) {
    const double cy = -surface.length_mm / 2 + hy * (static_cast<double>(j) + 0.5);
    for (std::size_t i = 0; i < px; ++i) {
      const double cx = -surface.width_mm / 2 + hx * (static_cast<double>(i) + 0.5);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          const double s = evaluate(surface, cx + 0.5 * hx * nodes[a], cy + 0.5 * hy * nodes[b]);
          total += weights[a] * weights[b] * (s + offset);
        }
      }
    }
  }
  return total * hx * hy / 4.0;
}

/// The pad rectangle in the x-z plane of T, counter-clockwise.
std::vector<Eigen::Vector2d> pad_footprint(const PadSurface& surface, const RigidTransform& f_to_t) {
  std::vector<Eigen::Vector2d> corners;
  const double hx = surface.width_mm / 2, hy = surface.length_mm / 2;
  for (const auto& c :
       {Eigen::Vector2d(-hx, -hy), Eigen::Vector2d(hx, -hy), Eigen::Vector2d(hx, hy), Eigen::Vector2d(-hx, hy)}) {
    const Eigen::Vector3d p = f_to_t.apply({c.x(), c.y(), 0.0});
    corners.emplace_back(p.x(), p.z());
  }
  if (solid_detail::twice_signed_area(corners) < 0) std::reverse(corners.begin(), corners.end());
  return corners;
}

void check_solid_inputs(const PadSurface& surface, double resolution_mm) {
  if (!surface.height) throw InvalidInput("solid: the pad surface has no height function S(x, y)");
  if (!(std::isfinite(surface.width_mm) && surface.width_mm > 0 && std::isfinite(surface.length_mm) &&
        surface.length_mm > 0)) {
    throw InvalidInput("solid: expected a positive pad size, got width " + num(surface.width_mm) + " mm, length " +
                       num(surface.length_mm) + " mm");
  }
  if (!resolution_in_range(resolution_mm)) {
    throw InvalidInput("solid: resolution_mm expected in " + std::string(resolution_range_text) + " mm, got " +
                       num(resolution_mm));
  }
}

MountGeometry checked_mount_geometry(const MountTemplate& mount) {
  try {
    return mount_geometry(mount);
  } catch (const InvalidInput& e) {
    throw InvalidInput(mount_name(mount) + ": " + e.what());
  }
}

/// The wall per node column of the print grid (docs/mounts.md, step 2).
struct Columns {
  /// The columns run along z of T at one x each (X^F = ±x of T) on a t_slot mount, so the pad may
  /// sink where the slot is lower; otherwise the body's front face is the wall everywhere.
  bool per_x = false;
  std::vector<double> x_t;     ///< x in T of column i
  std::vector<double> wall_y;  ///< W_i: every printed node keeps pad.min_height above it, y in T
  std::vector<double> slot_y;  ///< highest y of the slot (or the back face) within one grid step
};

// W_i = min(front, the top of the slot offset by a disc of min_wall (or min_wall over the back
// face) anywhere within one grid step of the column): every point of a printed cell lies within a
// step of its nodes, so it keeps min_wall to the slot. The slot's height within a step is kept for
// the floor of a sinking pad (pad_cut_levels).
Columns wall_columns(const Samples& g, const MountTemplate& mount, const MountGeometry& geometry) {
  Columns c;
  const Eigen::Matrix3d& r = mount.fingertip_to_tip.rotation;
  c.per_x = geometry.kind == MountKind::t_slot && std::abs(r(0, 0)) == 1.0;
  const double mw = mount.slot.min_wall_mm;
  const double step = std::max(g.dx, g.dy);
  for (std::size_t i = 0; i <= g.nx; ++i) {
    const double x = mount.fingertip_to_tip.apply({g.x(i), 0.0, 0.0}).x();
    c.x_t.push_back(x);
    if (!c.per_x) {
      c.wall_y.push_back(geometry.front_y);
      c.slot_y.push_back(geometry.slot_roof_y);
      continue;
    }
    const double offset = solid_detail::offset_top_over(geometry.slot_profile, x - step, x + step, mw);
    c.wall_y.push_back(std::min(geometry.front_y, std::max(geometry.back_y + mw, offset)));
    c.slot_y.push_back(
        std::max(geometry.back_y, solid_detail::polygon_top_over(geometry.slot_profile, x - step, x + step)));
  }
  return c;
}

// The shift that keeps every supported node pad.min_height above its column's wall. A pad whose
// lowest point lies more than pad.min_height above F's origin (the flat pad's face) moves in
// until it lies pad.min_height above it: the material under it would only make the tip thicker
// than the flat one and cost opening range, since the planner places any pad by its surface, not
// by F's origin (issue 13: tip I's corner cavity starts 1.52 mm above it). The allowance keeps
// surfaces that touch F's origin between print-grid nodes (a V-groove) where they are.
double shift_for_wall(const Samples& g, const Columns& columns, const MountTemplate& mount) {
  const double origin_y = mount.fingertip_to_tip.translation.y();
  const double m = mount.pad.min_height_mm;
  double for_wall = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) {
      if (g.supported[j * (g.nx + 1) + i] == 0) continue;
      const double need = columns.wall_y[i] + m - (origin_y + g.at(i, j));
      for_wall = std::max(for_wall, need);
    }
  }
  return std::max(for_wall, std::min(0.0, m - g.min));
}

/// Where the printed pad sits in T.
struct PadPlacement {
  double shift = 0;              ///< along +Z^F, mm
  RigidTransform printed;        ///< F → T of the printed pad (the template's frame moved by the shift)
  double floor_y = 0;            ///< the pad block's flat floor, y in T (the lowest of floor_ys when sunk)
  double highest = 0;            ///< highest pad point above the body's front face
  std::vector<double> lowest_z;  ///< per column: the lowest printed S (F, before the shift)
  std::size_t lifted = 0;        ///< nodes raised to lowest_z
  bool sunk = false;             ///< some node lies below front_y + pad.min_height
  std::vector<double> cut_ys;    ///< sunk: per column, the cut's bottom (the body's top under the pad), y in T
  std::vector<double> floor_ys;  ///< sunk: per column, the pad block's floor, y in T
  Columns columns;               ///< the wall per column
};

// Raises every node below its column's lowest printed height to it (only unsupported nodes can be,
// up to rounding); the cell centres, which choose the diagonals, follow.
void lift_to_wall(Samples& g, PadPlacement& place) {
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) {
      double& s = g.at(i, j);
      if (s < place.lowest_z[i] - 1e-9) ++place.lifted;
      s = std::max(s, place.lowest_z[i]);
    }
  }
  for (std::size_t j = 0; j < g.ny && !g.cell_centre_s.empty(); ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      double& c = g.cell_centre_s[j * g.nx + i];
      c = std::max({c, place.lowest_z[i], place.lowest_z[i + 1]});
    }
  }
  update_range(g);
}

// Levels of a sinking pad per column, in T: the cut's bottom g_i half a wall under the lowest pad
// point of the column and its neighbours (so g stays under every printed cell) and half a wall under
// the front, and the block's floor f_i half a wall under g_i, above the slot within a grid step.
// A neighbour's wall covers that slot within two steps, so g_i lies at least √(mw² − step²) − mw/2
// over it and f_i < g_i for any step under 0.86 mw (checked); f and g, linear between columns, then
// stay above the slot over every cell.
/// Spacing of the levels of the cut under a sinking pad, mm.
constexpr double cut_step = 0.25;

void pad_cut_levels(double lower, const Samples& g, const Columns& columns, const MountTemplate& mount,
                    const MountGeometry& geometry, PadPlacement& place) {
  const double origin_y = mount.fingertip_to_tip.translation.y() + place.shift;
  const double half_wall = 0.5 * mount.slot.min_wall_mm;
  const double above_slot = 0.5 * std::min(mount.pad.min_height_mm, half_wall);
  std::vector<double> lowest(g.nx + 1, std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) lowest[i] = std::min(lowest[i], origin_y + g.at(i, j));
  }
  for (std::size_t i = 0; i <= g.nx; ++i) {
    const double near = std::min({lowest[i], lowest[i == 0 ? 0 : i - 1], lowest[std::min(i + 1, g.nx)]});
    // On levels cut_step apart below the front (rounded down): the cut's bottom then bends only
    // where its level changes, not at every column, which left slivers that corefinement rounded
    // into degenerate faces (tip II at clearance 0.2).
    const double below_front = std::max(0.0, geometry.front_y - near);
    const double cut = geometry.front_y - half_wall - std::ceil(below_front / cut_step - 1e-9) * cut_step - lower;
    const double floor = std::max(columns.slot_y[i] + above_slot, cut - half_wall);
    if (!(floor < cut - 1e-6)) {
      throw SolverError("solid: no room for the floor of the sinking pad at x = " + num(columns.x_t[i]) +
                        " mm of T (cut at y = " + num(cut) + ", slot at " + num(columns.slot_y[i]) + ")");
    }
    place.cut_ys.push_back(cut);
    place.floor_ys.push_back(floor);
  }
  place.floor_y = *std::min_element(place.floor_ys.begin(), place.floor_ys.end());
}

void check_shift_policy(double shift, const Samples& g, const MountTemplate& mount, ThinWallPolicy thin_wall) {
  if (shift > 0 && thin_wall == ThinWallPolicy::fail) {
    throw InvalidInput("solid: the pad surface dips to S = " + num(g.min) + " mm, " + num(shift) +
                       " mm too low: it would leave less than slot.min_wall_mm = " + num(mount.slot.min_wall_mm) +
                       " mm over the slot of " + mount_name(mount) +
                       " (thin-wall policy 'fail'; policy 'shift' moves the surface up instead)");
  }
  if (shift > 0) {
    log_info("solid: pad surface shifted by " + num(shift) + " mm along +Z^F to keep " + num(mount.slot.min_wall_mm) +
             " mm of wall over the slot");
  } else if (shift < 0) {
    log_info("solid: pad surface moved in by " + num(-shift) + " mm along −Z^F: its lowest point " +
             num(mount.pad.min_height_mm) + " mm above the flat pad's face");
  }
}

// The shift, the lift of unsupported nodes to the wall (applied to g), the height check and the
// floor: flat, or per column with the cut when the pad sinks below the body's front face.
/// Whether place_pad builds a solid (logs, checks the policy and the height) or only answers where.
enum class PlaceMode { build, query };

PadPlacement place_pad(Samples& g, const MountTemplate& mount, const MountGeometry& geometry, ThinWallPolicy thin_wall,
                       PlaceMode mode) {
  const RigidTransform& frame = mount.fingertip_to_tip;
  const double origin_y = frame.translation.y();
  const double m = mount.pad.min_height_mm;
  PadPlacement place;
  place.columns = wall_columns(g, mount, geometry);
  const Columns& columns = place.columns;
  place.shift = shift_for_wall(g, columns, mount);
  const double shift = place.shift;
  if (mode == PlaceMode::build) check_shift_policy(shift, g, mount, thin_wall);
  for (const double wall : columns.wall_y) place.lowest_z.push_back(wall + m - origin_y - shift);
  lift_to_wall(g, place);
  place.highest = origin_y + shift + g.max - geometry.front_y;
  if (mode == PlaceMode::build && place.highest > mount.pad.max_height_mm + 1e-9) {
    throw InvalidInput(
        "solid: the pad surface rises " + num(place.highest) + " mm above the body's front face" +
        (shift > 0 ? " (after a shift of " + num(shift) + " mm for the minimum wall over the slot)" : std::string()) +
        ", more than pad.max_height_mm = " + num(mount.pad.max_height_mm) + " mm of " + mount_name(mount) +
        "; its height range is " + num(g.max - g.min) + " mm (S from " + num(g.min) + " to " + num(g.max) + " mm)");
  }
  place.printed = frame;
  place.printed.translation = frame.translation + frame.rotation * Eigen::Vector3d(0, 0, shift);
  const double lowest = origin_y + shift + g.min;
  place.sunk = columns.per_x && lowest < geometry.front_y + m - 1e-9;
  if (place.sunk) {
    pad_cut_levels(0.0, g, columns, mount, geometry, place);
    return place;
  }
  // Flat floor inside the body's front wall: halfway into it, and at least min_wall under the lowest
  // pad point, but always above the slot's roof (lowest ≥ front + min_height keeps it there).
  place.floor_y = std::max(geometry.slot_roof_y + 0.5 * mount.pad.min_height_mm,
                           std::min(geometry.front_y - 0.5 * mount.slot.min_wall_mm, lowest - mount.slot.min_wall_mm));
  return place;
}

// Area of the pad's footprint on the body's front face; warns when the pad overhangs the body.
double pad_overlap_area(const PadSurface& surface, const RigidTransform& printed, const MountGeometry& geometry,
                        const MountTemplate& mount) {
  const std::vector<Eigen::Vector2d> footprint = pad_footprint(surface, printed);
  const std::vector<Eigen::Vector2d> body_rect = {{geometry.min_x, geometry.bottom_z},
                                                  {geometry.max_x, geometry.bottom_z},
                                                  {geometry.max_x, geometry.top_z},
                                                  {geometry.min_x, geometry.top_z}};
  const double overlap_area = solid_detail::convex_intersection_area(footprint, body_rect);
  if (!(overlap_area > 0)) throw InvalidInput("solid: the pad does not overlap the body of " + mount_name(mount));
  const double pad_area = surface.width_mm * surface.length_mm;
  if (overlap_area < pad_area * (1 - 1e-9)) {
    log_warning("solid: the " + num(surface.width_mm, 1) + " × " + num(surface.length_mm, 1) +
                " mm pad overhangs the tip body of " + mount_name(mount) + " (" +
                num(100 * (1 - overlap_area / pad_area), 1) + " % of its area)");
  }
  return overlap_area;
}

/// The meshes the booleans combine, in T.
struct TipParts {
  TriangleMesh pad;   ///< pad block
  TriangleMesh body;  ///< body box, faces split where the pad block and the slot meet them
  TriangleMesh slot;  ///< slot prism, through the back face and the open lower end
  TriangleMesh cut;   ///< where the pad sinks: the body under the pad's footprint down to cut_ys (else empty)
};

// The cut under a sinking pad, on the pad block's own boundary coordinates (its walls and the cut's
// coincide exactly), and the levels where it meets the body's faces.
TriangleMesh sunk_pad_cut(const Samples& g, const PadPlacement& place, const TriangleMesh& pad,
                          const MountGeometry& geometry, std::vector<double>& xs, std::vector<double>& ys) {
  std::vector<std::pair<double, double>> bottom;  // (x in T, cut y), by x
  for (std::size_t i = 0; i <= g.nx; ++i) bottom.emplace_back(pad.vertices[i].x(), place.cut_ys[i]);
  std::sort(bottom.begin(), bottom.end());
  std::vector<double> cut_x, cut_y;
  for (const auto& [x, y] : bottom) {
    cut_x.push_back(x);
    cut_y.push_back(y);
  }
  // The body's faces are split where the cut's bottom bends (its ends, and kinks between columns).
  for (std::size_t k = 0; k < cut_x.size(); ++k) {
    const bool end = k == 0 || k + 1 == cut_x.size();
    if (end || std::abs((cut_y[k] - cut_y[k - 1]) * (cut_x[k + 1] - cut_x[k]) -
                        (cut_y[k + 1] - cut_y[k]) * (cut_x[k] - cut_x[k - 1])) > 1e-12) {
      xs.push_back(cut_x[k]);
    }
  }
  ys.insert(ys.end(), {place.cut_ys.front(), place.cut_ys.back(), place.floor_ys.front(), place.floor_ys.back()});
  // Where the pad is flush with a face of the body, the cut runs 1 mm past it: a cut wall in the
  // plane of a body face makes the difference round its output into crossing slivers. Outside the
  // body it bends down, so its bottom keeps a vertex on the body's face: an edge crossing the face
  // would meet it at a constructed, rounded point (a sliver again).
  if (cut_x.front() == geometry.min_x) {
    cut_x.insert(cut_x.begin(), geometry.min_x - 1.0);
    cut_y.insert(cut_y.begin(), cut_y.front() - 0.5);
  }
  if (cut_x.back() == geometry.max_x) {
    cut_x.push_back(geometry.max_x + 1.0);
    cut_y.push_back(cut_y.back() - 0.5);
  }
  const double z_a = pad.vertices.front().z();
  const double z_b = pad.vertices[(g.nx + 1) * g.ny].z();
  double z0 = std::min(z_a, z_b), z1 = std::max(z_a, z_b);
  if (z0 == geometry.bottom_z) z0 -= 1.0;
  if (z1 == geometry.top_z) z1 += 1.0;
  return solid_detail::pad_cut_prism(cut_x, cut_y, geometry.front_y + 1.0, z0, z1);
}

TipParts tip_parts(const Samples& g, const PadPlacement& place, const MountGeometry& geometry) {
  TipParts parts;
  parts.pad =
      pad_block(g, place.printed, place.sunk ? place.floor_ys : std::vector<double>(g.nx + 1, place.floor_y), geometry);
  std::vector<double> xs, ys = {place.floor_y}, zs;
  if (place.sunk) parts.cut = sunk_pad_cut(g, place, parts.pad, geometry, xs, ys);
  for (const auto& p : geometry.slot_profile) {
    ys.push_back(p.y());
    if (std::abs(p.y() - geometry.back_y) < 1e-12) xs.push_back(p.x());
  }
  const Eigen::Matrix3d& rotation = place.printed.rotation;
  const bool axis_aligned = (std::abs(rotation(0, 0)) == 1.0 || std::abs(rotation(2, 0)) == 1.0) &&
                            (std::abs(rotation(0, 1)) == 1.0 || std::abs(rotation(2, 1)) == 1.0);
  if (axis_aligned) {  // the pad's walls are planes x = const and z = const: put body edges there
    const Eigen::Vector3d& first = parts.pad.vertices.front();
    const Eigen::Vector3d& last = parts.pad.vertices[(g.nx + 1) * (g.ny + 1) - 1];
    xs.insert(xs.end(), {first.x(), last.x()});
    zs.insert(zs.end(), {first.z(), last.z()});
  }
  parts.body = solid_detail::make_grid_box({solid_detail::box_levels(geometry.min_x, geometry.max_x, xs),
                                            solid_detail::box_levels(geometry.back_y, geometry.front_y, ys),
                                            solid_detail::box_levels(geometry.bottom_z, geometry.top_z, zs)});
  if (geometry.kind == MountKind::block) return parts;  // no slot: boxes and holes come from the template
  std::vector<Eigen::Vector2d> slot_profile = geometry.slot_profile;
  const double slot_back = geometry.back_y - 1.0;
  for (auto& p : slot_profile) {
    if (std::abs(p.y() - geometry.back_y) < 1e-12) p.y() = slot_back;
  }
  parts.slot = solid_detail::make_prism(slot_profile, geometry.bottom_z - 1.0, geometry.slot_top_z);
  return parts;
}

// Design checks on the output mesh itself, and the thinnest wall: on a t_slot mount, every vertex
// over the slot's length, off the slot's surface and the back face, keeps min_wall to the slot (the
// slot offset by a disc of min_wall); on a block mount, none lies in the band of min_wall under the
// base's front face. None is higher than max_height.
void add_design_checks(const MountTemplate& mount, const MountGeometry& geometry, SolidResult& result) {
  const bool block = geometry.kind == MountKind::block;
  const double mw = mount.slot.min_wall_mm;
  std::size_t in_band = 0;
  double top = -std::numeric_limits<double>::infinity();
  double thinnest = std::numeric_limits<double>::infinity();
  for (const auto& v : result.mesh.vertices) {
    top = std::max(top, v.y());
    // Vertices on the body's lower end face (where a flush pad's end wall merges with it) are
    // on the outside, not in the wall.
    if (!(v.z() > geometry.bottom_z + 1e-6 && v.z() <= geometry.slot_top_z - (block ? 1e-6 : 0.0))) continue;
    if (block) {  // no slot: the holes must leave min_wall under the whole base
      if (!(v.x() > geometry.min_x + 1e-6 && v.x() < geometry.max_x - 1e-6 && v.y() > geometry.slot_roof_y + 1e-6))
        continue;
      thinnest = std::min(thinnest, v.y() - geometry.slot_roof_y);
      if (v.y() < geometry.slot_roof_y + mw - 1e-6) ++in_band;
      continue;
    }
    if (!(v.y() > geometry.back_y + 1e-9)) continue;
    const double d = solid_detail::distance_to_polygon(geometry.slot_profile, {v.x(), v.y()});
    if (d < 1e-6) continue;  // on the slot's surface
    thinnest = std::min(thinnest, d);
    if (d < mw - 1e-6) ++in_band;
  }
  result.min_wall_over_slot_mm = thinnest;
  result.thickness_mm = top - geometry.back_y;
  result.validation.push_back(
      {block ? "wall_under_pad" : "wall_over_slot", in_band == 0,
       std::string(block ? "thinnest material over the holes " : "thinnest material around the slot ") + num(thinnest) +
           " mm (limit " + num(mw) + " mm), " + std::to_string(in_band) + " vertices in the band"});
  result.validation.push_back({"max_pad_height", top - geometry.front_y <= mount.pad.max_height_mm + 1e-6,
                               "highest point " + num(top - geometry.front_y) +
                                   " mm above the body's front face (limit " + num(mount.pad.max_height_mm) + " mm)"});
}

// The independent volume estimate: the analytic body, plus ∫∫ of the printed (lifted) surface down
// to the block's floor, less the part of the block inside the body (a slab, or per column where the
// pad sinks).
double expected_volume(const PadSurface& surface, const SolidPadPlacement& where, const PadPlacement& place,
                       const Samples& g, const MountTemplate& mount, const MountGeometry& geometry, double body_volume,
                       double overlap_area) {
  PadSurface lifted = surface;
  lifted.height = [&surface, &where](double x, double y) { return std::max(surface.height(x, y), where.lowest_at(x)); };
  const double origin_y = mount.fingertip_to_tip.translation.y() + place.shift;
  if (!place.sunk) {
    return body_volume + integrate(lifted, origin_y - place.floor_y) -
           (geometry.front_y - place.floor_y) * overlap_area;
  }
  std::vector<std::pair<double, double>> floor;  // (x in T, floor y), by x
  for (std::size_t i = 0; i <= g.nx; ++i) {
    floor.emplace_back(place.printed.apply({g.x(i), 0.0, 0.0}).x(), place.floor_ys[i]);
  }
  std::sort(floor.begin(), floor.end());
  std::vector<double> xs, fs, below_front;
  for (const auto& [x, f] : floor) {
    xs.push_back(x);
    fs.push_back(f);
    below_front.push_back(geometry.front_y - f);
  }
  const double z_mid = place.printed.translation.z();
  const double z_lo = std::max(geometry.bottom_z, z_mid - 0.5 * surface.length_mm);
  const double z_hi = std::min(geometry.top_z, z_mid + 0.5 * surface.length_mm);
  const double inside_z = std::max(0.0, z_hi - z_lo);
  return body_volume + integrate(lifted, origin_y) -
         surface.length_mm * solid_detail::integrate_polyline(xs, fs, xs.front(), xs.back()) -
         inside_z * solid_detail::integrate_polyline(xs, below_front, geometry.min_x, geometry.max_x);
}

SolidPadPlacement public_placement(const Samples& g, const PadPlacement& place, const MountGeometry& geometry) {
  SolidPadPlacement out;
  out.pad_shift_mm = place.shift;
  for (std::size_t i = 0; i <= g.nx; ++i) out.column_x_mm.push_back(g.x(i));
  out.lowest_z_mm = place.lowest_z;
  out.sunk = place.sunk;
  out.body_top_under_pad_y_mm =
      place.sunk ? *std::min_element(place.cut_ys.begin(), place.cut_ys.end()) : geometry.front_y;
  return out;
}

// valid = every check passed; with throw_on_invalid a failure is a SolverError listing the failed checks.
void conclude_validation(const SolidOptions& options, SolidResult& result) {
  result.valid = std::all_of(result.validation.begin(), result.validation.end(),
                             [](const ValidationCheck& c) { return c.passed; });
  if (!result.valid && options.throw_on_invalid) {
    std::string failed;
    for (const auto& c : result.validation) {
      if (!c.passed) failed += (failed.empty() ? "" : "; ") + c.name + " (" + c.detail + ")";
    }
    throw SolverError("solid: the fingertip solid failed validation: " + failed);
  }
}

}  // namespace

double SolidPadPlacement::lowest_at(double x) const {
  if (column_x_mm.empty()) return -std::numeric_limits<double>::infinity();
  if (x <= column_x_mm.front()) return lowest_z_mm.front();
  if (x >= column_x_mm.back()) return lowest_z_mm.back();
  const auto k =
      static_cast<std::size_t>(std::upper_bound(column_x_mm.begin(), column_x_mm.end(), x) - column_x_mm.begin());
  const double a = (x - column_x_mm[k - 1]) / (column_x_mm[k] - column_x_mm[k - 1]);
  return (1 - a) * lowest_z_mm[k - 1] + a * lowest_z_mm[k];
}

SolidPadPlacement solid_pad_placement(const PadSurface& surface, const MountTemplate& mount, double resolution_mm,
                                      const PadSupportTest& supported) {
  check_solid_inputs(surface, resolution_mm);
  const MountGeometry geometry = checked_mount_geometry(mount);
  Samples g = pad_grid(surface, resolution_mm);
  sample_nodes(surface, supported, g);
  const PadPlacement place = place_pad(g, mount, geometry, ThinWallPolicy::shift, PlaceMode::query);
  return public_placement(g, place, geometry);
}

double solid_pad_shift(const PadSurface& surface, const MountTemplate& mount, double resolution_mm,
                       const PadSupportTest& supported) {
  return solid_pad_placement(surface, mount, resolution_mm, supported).pad_shift_mm;
}

namespace {

/// The solid of a placed pad: parts, booleans, validation and design checks (not concluded).
SolidResult assemble_tip(const PadSurface& surface, const MountTemplate& mount, const SolidOptions& options,
                         const MountGeometry& geometry, const Samples& g, const PadPlacement& place,
                         const SolidPadPlacement& where, double overlap_area) {
  const TipParts parts = tip_parts(g, place, geometry);
  SolidResult result;
  Stopwatch phase;
  // A block mount's body volume is measured on its own mesh (boxes and holes have no closed form here).
  double body_volume = geometry.volume_mm3;
  result.mesh =
      geometry.kind == MountKind::block
          ? solid_detail::boolean_block_tip(parts.body, solid_detail::block_box_meshes(mount),
                                            solid_detail::block_hole_meshes(mount, 1.0), parts.pad, body_volume)
          : solid_detail::boolean_tip(parts.body, parts.slot, parts.pad, parts.cut);
  log_debug("solid: booleans on " + std::to_string(parts.pad.faces.size()) + " pad triangles took " +
            num(phase.seconds()) + " s");
  result.triangles = result.mesh.faces.size();
  result.pad_shift_mm = place.shift;
  result.fingertip_to_tip = place.printed;
  result.floor_y_mm = place.floor_y;
  result.grid_x = g.nx;
  result.grid_y = g.ny;
  result.max_pad_height_mm = place.highest;
  result.lifted_fraction = static_cast<double>(place.lifted) / static_cast<double>(g.node.size());
  result.sunk = place.sunk;
  result.body_top_under_pad_y_mm = where.body_top_under_pad_y_mm;
  result.expected_volume_mm3 = expected_volume(surface, where, place, g, mount, geometry, body_volume, overlap_area);
  phase.restart();
  result.validation = validate_solid_mesh(result.mesh, result.expected_volume_mm3, options.volume_tolerance);
  log_debug("solid: validation of " + std::to_string(result.mesh.faces.size()) + " triangles took " +
            num(phase.seconds()) + " s");
  result.volume_mm3 = signed_volume(result.mesh);
  add_design_checks(mount, geometry, result);
  result.valid = std::all_of(result.validation.begin(), result.validation.end(),
                             [](const ValidationCheck& c) { return c.passed; });
  return result;
}

}  // namespace

SolidResult build_fingertip_solid(const PadSurface& surface, const MountTemplate& mount, const SolidOptions& options) {
  check_solid_inputs(surface, options.resolution_mm);
  if (!(options.volume_tolerance > 0 && options.volume_tolerance < 1)) {
    throw InvalidInput("solid: volume_tolerance expected in (0, 1), got " + num(options.volume_tolerance, 4));
  }
  const MountGeometry geometry = checked_mount_geometry(mount);
  Samples g = sample(surface, options.supported, options.resolution_mm);
  PadPlacement place = place_pad(g, mount, geometry, options.thin_wall, PlaceMode::build);
  const SolidPadPlacement where = public_placement(g, place, geometry);
  const double overlap_area = pad_overlap_area(surface, place.printed, geometry, mount);
  // The cut and the floor under a sinking pad are inside the tip: lowering them changes no outer
  // face. Corefinement rounds its output, and some layouts of the cut's caps against the pad block's
  // coplanar end walls round into slivers (tip II of the example at clearance −0.1), so a failed
  // layout is retried with the cut 0.1 mm lower, up to three times.
  constexpr int layouts = 4;
  SolidResult result;
  for (int layout = 0; layout < (place.sunk ? layouts : 1); ++layout) {
    const bool last = !place.sunk || layout + 1 == layouts;
    if (layout > 0) {
      place.cut_ys.clear();
      place.floor_ys.clear();
      pad_cut_levels(0.1 * layout, g, place.columns, mount, geometry, place);
    }
    try {
      result = assemble_tip(surface, mount, options, geometry, g, place, where, overlap_area);
    } catch (const SolverError& e) {
      if (last) throw;
      log_debug(std::string("solid: layout ") + std::to_string(layout) + " of the cut failed: " + e.what());
      continue;
    }
    if (result.valid || last) break;
    log_debug("solid: layout " + std::to_string(layout) + " of the cut failed validation; lowering the cut");
  }
  conclude_validation(options, result);
  return result;
}

}  // namespace tipforge
