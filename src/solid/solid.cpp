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
#include <limits>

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
  std::vector<double> node;           ///< S at node (i, j), index j·(nx+1) + i
  std::vector<double> cell_centre_s;  ///< S at the centre of cell (i, j), index j·nx + i
  double min = 0, max = 0;

  [[nodiscard]] double x(std::size_t i) const { return i == nx ? -x0 : x0 + dx * static_cast<double>(i); }
  [[nodiscard]] double y(std::size_t j) const { return j == ny ? -y0 : y0 + dy * static_cast<double>(j); }
  [[nodiscard]] double at(std::size_t i, std::size_t j) const { return node[j * (nx + 1) + i]; }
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

// S at every node of the grid, and its range.
void sample_nodes(const PadSurface& surface, Samples& g) {
  g.node.resize((g.nx + 1) * (g.ny + 1));
  g.min = std::numeric_limits<double>::infinity();
  g.max = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) {
      const double s = evaluate(surface, g.x(i), g.y(j));
      g.node[j * (g.nx + 1) + i] = s;
      g.min = std::min(g.min, s);
      g.max = std::max(g.max, s);
    }
  }
}

Samples sample(const PadSurface& surface, double resolution) {
  Samples g = pad_grid(surface, resolution);
  sample_nodes(surface, g);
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
/// is closer to S at the cell centre), vertical side walls and a flat floor at floor_y.
TriangleMesh pad_block(const Samples& g, const RigidTransform& f_to_t, double floor_y, const MountGeometry& body) {
  TriangleMesh mesh;
  const std::size_t row = g.nx + 1;
  const std::size_t n = row * (g.ny + 1);
  mesh.vertices.resize(2 * n);
  const double floor_f = floor_y - f_to_t.translation.y();  // Z^F = +y of T
  for (std::size_t j = 0; j <= g.ny; ++j) {
    for (std::size_t i = 0; i <= g.nx; ++i) {
      const std::size_t k = j * row + i;
      Eigen::Vector3d top = f_to_t.apply({g.x(i), g.y(j), g.at(i, j)});
      Eigen::Vector3d bottom = f_to_t.apply({g.x(i), g.y(j), floor_f});
      for (Eigen::Vector3d* p : {&top, &bottom}) {
        p->x() = snap(p->x(), body.min_x, body.max_x);
        p->z() = snap(p->z(), body.bottom_z, body.top_z);
      }
      bottom.y() = floor_y;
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

// Minimum wall over the slot: the body's front face lies min_wall above the slot's roof and every
// pad point must stay pad.min_height above it. Otherwise the surface is shifted along +Z^F. A pad
// whose lowest point lies more than pad.min_height above F's origin (the flat pad's face) moves in
// until it lies pad.min_height above it: the material under it would only make the tip thicker
// than the flat one and cost opening range, since the planner places any pad by its surface, not
// by F's origin (issue 13: tip I's corner cavity starts 1.52 mm above it). The allowance keeps
// surfaces that touch F's origin between print-grid nodes (a V-groove) where they are.
double shift_for_lowest(double lowest_s, const MountTemplate& mount, const MountGeometry& geometry) {
  const double lowest_needed = geometry.front_y + mount.pad.min_height_mm;
  const double for_wall = lowest_needed - (mount.fingertip_to_tip.translation.y() + lowest_s);
  return std::max(for_wall, std::min(0.0, mount.pad.min_height_mm - lowest_s));
}

/// Where the printed pad sits in T.
struct PadPlacement {
  double shift = 0;        ///< along +Z^F, mm
  RigidTransform printed;  ///< F → T of the printed pad (the template's frame moved by the shift)
  double floor_y = 0;      ///< the pad block's flat floor, y in T
  double highest = 0;      ///< highest pad point above the body's front face
};

PadPlacement place_pad(const Samples& g, const MountTemplate& mount, const MountGeometry& geometry,
                       ThinWallPolicy thin_wall) {
  const RigidTransform& frame = mount.fingertip_to_tip;
  const double origin_y = frame.translation.y();
  PadPlacement place;
  place.shift = shift_for_lowest(g.min, mount, geometry);
  const double shift = place.shift;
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
  place.highest = origin_y + shift + g.max - geometry.front_y;
  if (place.highest > mount.pad.max_height_mm + 1e-9) {
    throw InvalidInput(
        "solid: the pad surface rises " + num(place.highest) + " mm above the body's front face" +
        (shift > 0 ? " (after a shift of " + num(shift) + " mm for the minimum wall over the slot)" : std::string()) +
        ", more than pad.max_height_mm = " + num(mount.pad.max_height_mm) + " mm of " + mount_name(mount) +
        "; its height range is " + num(g.max - g.min) + " mm (S from " + num(g.min) + " to " + num(g.max) + " mm)");
  }
  place.printed = frame;
  place.printed.translation = frame.translation + frame.rotation * Eigen::Vector3d(0, 0, shift);
  const double lowest = origin_y + shift + g.min;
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

/// The three meshes the booleans combine, in T.
struct TipParts {
  TriangleMesh pad;   ///< pad block
  TriangleMesh body;  ///< body box, faces split where the pad block and the slot meet them
  TriangleMesh slot;  ///< slot prism, through the back face and the open lower end
};

TipParts tip_parts(const Samples& g, const PadPlacement& place, const MountGeometry& geometry) {
  TipParts parts;
  parts.pad = pad_block(g, place.printed, place.floor_y, geometry);
  std::vector<double> xs, ys = {place.floor_y}, zs;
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

// Design checks on the output mesh itself: no vertex of the solid in the band between the slot's
// roof and min_wall above it (over the slot's footprint), none higher than max_height.
void add_design_checks(const MountTemplate& mount, const MountGeometry& geometry, SolidResult& result) {
  const double band_low = geometry.slot_roof_y + 1e-6;
  const double band_high = geometry.slot_roof_y + mount.slot.min_wall_mm - 1e-6;
  double slot_min_x = std::numeric_limits<double>::infinity(), slot_max_x = -slot_min_x;
  for (const auto& p : geometry.slot_profile)
    slot_min_x = std::min(slot_min_x, p.x()), slot_max_x = std::max(slot_max_x, p.x());
  const bool block = geometry.kind == MountKind::block;
  if (block) {  // no slot: the holes must leave min_wall under the whole base
    slot_min_x = geometry.min_x, slot_max_x = geometry.max_x;
  }
  std::size_t in_band = 0;
  double top = -std::numeric_limits<double>::infinity();
  double min_above_roof = std::numeric_limits<double>::infinity();
  for (const auto& v : result.mesh.vertices) {
    top = std::max(top, v.y());
    // Vertices on the body's lower end face (where a flush pad's end wall merges with it) are
    // on the outside, not in the wall.
    const bool over_slot = v.x() > slot_min_x + 1e-6 && v.x() < slot_max_x - 1e-6 && v.z() > geometry.bottom_z + 1e-6 &&
                           v.z() <= geometry.slot_top_z - (block ? 1e-6 : 0.0);
    if (over_slot && v.y() > band_low) min_above_roof = std::min(min_above_roof, v.y() - geometry.slot_roof_y);
    if (over_slot && v.y() > band_low && v.y() < band_high) ++in_band;
  }
  result.min_wall_over_slot_mm = min_above_roof;
  result.thickness_mm = top - geometry.back_y;
  result.validation.push_back(
      {block ? "wall_under_pad" : "wall_over_slot", in_band == 0,
       std::string(block ? "thinnest material over the holes " : "thinnest material over the slot ") +
           num(min_above_roof) + " mm (limit " + num(mount.slot.min_wall_mm) + " mm), " + std::to_string(in_band) +
           " vertices in the band"});
  result.validation.push_back({"max_pad_height", top - geometry.front_y <= mount.pad.max_height_mm + 1e-6,
                               "highest point " + num(top - geometry.front_y) +
                                   " mm above the body's front face (limit " + num(mount.pad.max_height_mm) + " mm)"});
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

double solid_pad_shift(const PadSurface& surface, const MountTemplate& mount, double resolution_mm) {
  check_solid_inputs(surface, resolution_mm);
  const MountGeometry geometry = checked_mount_geometry(mount);
  Samples g = pad_grid(surface, resolution_mm);
  sample_nodes(surface, g);
  return shift_for_lowest(g.min, mount, geometry);
}

SolidResult build_fingertip_solid(const PadSurface& surface, const MountTemplate& mount, const SolidOptions& options) {
  check_solid_inputs(surface, options.resolution_mm);
  if (!(options.volume_tolerance > 0 && options.volume_tolerance < 1)) {
    throw InvalidInput("solid: volume_tolerance expected in (0, 1), got " + num(options.volume_tolerance, 4));
  }
  const MountGeometry geometry = checked_mount_geometry(mount);
  const Samples g = sample(surface, options.resolution_mm);
  const PadPlacement place = place_pad(g, mount, geometry, options.thin_wall);
  const double overlap_area = pad_overlap_area(surface, place.printed, geometry, mount);
  const TipParts parts = tip_parts(g, place, geometry);

  SolidResult result;
  Stopwatch phase;
  // A block mount's body volume is measured on its own mesh (boxes and holes have no closed form here).
  double body_volume = geometry.volume_mm3;
  result.mesh =
      geometry.kind == MountKind::block
          ? solid_detail::boolean_block_tip(parts.body, solid_detail::block_box_meshes(mount),
                                            solid_detail::block_hole_meshes(mount, 1.0), parts.pad, body_volume)
          : solid_detail::boolean_tip(parts.body, parts.slot, parts.pad);
  log_debug("solid: booleans on " + std::to_string(parts.pad.faces.size()) + " pad triangles took " +
            num(phase.seconds()) + " s");
  result.triangles = result.mesh.faces.size();
  result.pad_shift_mm = place.shift;
  result.fingertip_to_tip = place.printed;
  result.floor_y_mm = place.floor_y;
  result.grid_x = g.nx;
  result.grid_y = g.ny;
  result.max_pad_height_mm = place.highest;
  const double origin_y = mount.fingertip_to_tip.translation.y();
  result.expected_volume_mm3 = body_volume + integrate(surface, origin_y + place.shift - place.floor_y) -
                               (geometry.front_y - place.floor_y) * overlap_area;

  phase.restart();
  result.validation = validate_solid_mesh(result.mesh, result.expected_volume_mm3, options.volume_tolerance);
  log_debug("solid: validation of " + std::to_string(result.mesh.faces.size()) + " triangles took " +
            num(phase.seconds()) + " s");
  result.volume_mm3 = signed_volume(result.mesh);
  add_design_checks(mount, geometry, result);
  conclude_validation(options, result);
  return result;
}

}  // namespace tipforge
