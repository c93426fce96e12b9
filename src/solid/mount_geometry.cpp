// The tip body and its T-slot derived from a mount template, and the small polygon helpers that
// build them as meshes (no CGAL here: the booleans are in cgal_solid.cpp).

#include "solid_internal.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/solid/mount.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace tipforge {
namespace solid_detail {

double twice_signed_area(const std::vector<Eigen::Vector2d>& polygon) {
  double a = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

namespace {
double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

std::vector<Eigen::Vector2d> clean_polygon(std::vector<Eigen::Vector2d> polygon, double tolerance) {
  bool changed = true;
  while (changed && polygon.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < polygon.size() && polygon.size() >= 3; ++i) {
      const std::size_t n = polygon.size();
      const Eigen::Vector2d& prev = polygon[(i + n - 1) % n];
      const Eigen::Vector2d& cur = polygon[i];
      const Eigen::Vector2d& next = polygon[(i + 1) % n];
      const bool duplicate = (cur - prev).norm() <= tolerance;
      const double scale = std::max((cur - prev).norm(), (next - cur).norm());
      const bool collinear = std::abs(cross(prev, cur, next)) <= tolerance * scale && (cur - prev).dot(next - cur) > 0;
      if (duplicate || collinear) {
        polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return polygon;
}

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<int> remaining(polygon.size());
  for (std::size_t i = 0; i < polygon.size(); ++i) remaining[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> triangles;
  auto at = [&](int k) -> const Eigen::Vector2d& { return polygon[static_cast<std::size_t>(k)]; };
  while (remaining.size() > 3) {
    bool clipped = false;
    const std::size_t n = remaining.size();
    for (std::size_t i = 0; i < n; ++i) {
      const int a = remaining[(i + n - 1) % n];
      const int b = remaining[i];
      const int c = remaining[(i + 1) % n];
      if (cross(at(a), at(b), at(c)) <= 0) continue;  // reflex or flat corner
      bool blocked = false;
      for (const int k : remaining) {
        if (k == a || k == b || k == c) continue;
        const Eigen::Vector2d& p = at(k);
        if (cross(at(a), at(b), p) >= 0 && cross(at(b), at(c), p) >= 0 && cross(at(c), at(a), p) >= 0) {
          blocked = true;
          break;
        }
      }
      if (blocked) continue;
      triangles.push_back({a, b, c});
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) throw SolverError("solid: could not triangulate a slot profile polygon (it is not simple)");
  }
  triangles.push_back({remaining[0], remaining[1], remaining[2]});
  return triangles;
}

TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& profile, double z0, double z1) {
  TriangleMesh mesh;
  const int n = static_cast<int>(profile.size());
  for (const auto& p : profile) mesh.vertices.emplace_back(p.x(), p.y(), z0);
  for (const auto& p : profile) mesh.vertices.emplace_back(p.x(), p.y(), z1);
  for (const auto& t : triangulate_polygon(profile)) {
    mesh.faces.push_back({t[0] + n, t[1] + n, t[2] + n});  // top, normal +z
    mesh.faces.push_back({t[0], t[2], t[1]});              // bottom, normal −z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.faces.push_back({i, j, j + n});
    mesh.faces.push_back({i, j + n, i + n});
  }
  return mesh;
}

std::vector<double> box_levels(double lo, double hi, std::vector<double> inner) {
  std::sort(inner.begin(), inner.end());
  std::vector<double> out = {lo};
  for (const double v : inner) {
    if (v > out.back() + 1e-9 && v < hi - 1e-9) out.push_back(v);
  }
  out.push_back(hi);
  return out;
}

TriangleMesh make_grid_box(const std::array<std::vector<double>, 3>& levels) {
  TriangleMesh mesh;
  std::map<std::array<std::size_t, 3>, int> index;
  auto vertex = [&](const std::array<std::size_t, 3>& k) {
    const auto [it, added] = index.emplace(k, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.emplace_back(levels[0][k[0]], levels[1][k[1]], levels[2][k[2]]);
    return it->second;
  };
  for (std::size_t w = 0; w < 3; ++w) {
    const std::size_t u = (w + 1) % 3, v = (w + 2) % 3;  // u × v = w
    for (const bool at_max : {false, true}) {
      const std::size_t kw = at_max ? levels[w].size() - 1 : 0;
      for (std::size_t i = 0; i + 1 < levels[u].size(); ++i) {
        for (std::size_t j = 0; j + 1 < levels[v].size(); ++j) {
          auto corner = [&](std::size_t di, std::size_t dj) {
            std::array<std::size_t, 3> k{};
            k[w] = kw, k[u] = i + di, k[v] = j + dj;
            return vertex(k);
          };
          const int a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
          if (at_max) {
            mesh.faces.push_back({a, b, c});
            mesh.faces.push_back({a, c, d});
          } else {
            mesh.faces.push_back({a, c, b});
            mesh.faces.push_back({a, d, c});
          }
        }
      }
    }
  }
  return mesh;
}

double convex_intersection_area(const std::vector<Eigen::Vector2d>& subject, const std::vector<Eigen::Vector2d>& clip) {
  std::vector<Eigen::Vector2d> output = subject;
  for (std::size_t e = 0; e < clip.size() && !output.empty(); ++e) {
    const Eigen::Vector2d& a = clip[e];
    const Eigen::Vector2d& b = clip[(e + 1) % clip.size()];
    std::vector<Eigen::Vector2d> input;
    input.swap(output);
    for (std::size_t i = 0; i < input.size(); ++i) {
      const Eigen::Vector2d& p = input[i];
      const Eigen::Vector2d& q = input[(i + 1) % input.size()];
      const double sp = cross(a, b, p);
      const double sq = cross(a, b, q);
      if (sp >= 0) output.push_back(p);
      if ((sp >= 0) != (sq >= 0)) output.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return output.size() < 3 ? 0.0 : 0.5 * std::abs(twice_signed_area(output));
}

std::vector<Eigen::Vector2d> slot_profile(const SlotProfileInput& in, double back_y) {
  const double c = in.clearance;
  const double floor_y = in.flange_bottom - c;
  const double chamfer = c * (std::sqrt(2.0) - 1.0);  // a 45° edge offset by c moves c(√2 − 1) along the axes
  const double top = in.flange_top + c;
  const bool ridge = in.ridge_half > 0 && in.ridge_height > 0;
  // Right half from the back face upward (u = x − centre_x).
  std::vector<Eigen::Vector2d> right;
  right.emplace_back(in.web_half + c, back_y);
  if (in.gusset > 0) {
    right.emplace_back(in.web_half + c, in.flange_bottom - in.gusset - chamfer);
    right.emplace_back(in.web_half + in.gusset + chamfer, floor_y);
  } else {
    right.emplace_back(in.web_half + c, floor_y);
  }
  right.emplace_back(in.flange_half + c, floor_y);
  right.emplace_back(in.flange_half + c, top);
  if (ridge) {
    right.emplace_back(in.ridge_half + c, top);
    right.emplace_back(in.ridge_half + c, in.flange_top + in.ridge_height + c);
  }
  std::vector<Eigen::Vector2d> polygon;
  polygon.reserve(2 * right.size());
  for (const auto& p : right) polygon.emplace_back(in.centre_x + p.x(), p.y());
  for (auto it = right.rbegin(); it != right.rend(); ++it) polygon.emplace_back(in.centre_x - it->x(), it->y());
  return clean_polygon(polygon);
}

}  // namespace solid_detail

namespace {
/// A finite orthonormal matrix (within 1e-6), right-handed (det +1) when `proper`.
bool is_rotation(const Eigen::Matrix3d& m, bool proper = true) {
  return m.allFinite() && (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         (!proper || std::abs(m.determinant() - 1.0) < 1e-6);
}

std::string num(double v) {
  return format_number(v, 4);
}
[[noreturn]] void bad(const std::string& key, const std::string& message) {
  throw InvalidInput(key + ": " + message);
}

// Every length finite, and the rail, slot and pad dimensions consistent with each other.
void check_template_lengths(const MountTemplate& mount) {
  const RailSpec& r = mount.rail;
  const SlotSpec& s = mount.slot;
  const BodySpec& b = mount.body;
  const PadSpec& p = mount.pad;
  const double c = s.clearance_mm;
  auto finite = [](double v) { return std::isfinite(v); };
  for (const double v : {r.centre_x_mm,
                         r.web_width_mm,
                         r.gusset_mm,
                         r.flange_width_mm,
                         r.flange_bottom_y_mm,
                         r.flange_top_y_mm,
                         r.ridge_width_mm,
                         r.ridge_height_mm,
                         r.back_limit_y_mm,
                         r.end_z_mm,
                         c,
                         s.neck_depth_mm,
                         s.cap_mm,
                         s.min_wall_mm,
                         b.width_mm,
                         b.length_mm,
                         p.width_mm,
                         p.length_mm,
                         p.max_height_mm,
                         p.min_height_mm}) {
    if (!finite(v)) bad("mount", "every length must be a finite number");
  }
  if (!(r.web_width_mm > 0)) bad("rail.web_width_mm", "expected a positive width, got " + num(r.web_width_mm));
  if (!(r.gusset_mm >= 0)) bad("rail.gusset_mm", "expected a number ≥ 0, got " + num(r.gusset_mm));
  if (!(r.ridge_width_mm >= 0 && r.ridge_height_mm >= 0)) {
    bad("rail.ridge_width_mm", "expected ridge width and height ≥ 0");
  }
  if (!(std::abs(c) < 1.0)) bad("slot.clearance_mm", "expected a clearance between -1 and 1 mm, got " + num(c));
  if (!(r.flange_width_mm > r.web_width_mm + 2 * r.gusset_mm + 0.1)) {
    bad("rail.flange_width_mm", "expected a flange wider than the web plus its gussets (" +
                                    num(r.web_width_mm + 2 * r.gusset_mm) + " mm), got " + num(r.flange_width_mm));
  }
  if (!(r.flange_top_y_mm - r.flange_bottom_y_mm + 2 * c > 0.1)) {
    bad("rail.flange_top_y_mm", "expected flange_top_y_mm above flange_bottom_y_mm (with the clearance), got " +
                                    num(r.flange_bottom_y_mm) + " … " + num(r.flange_top_y_mm));
  }
  if (!(r.web_width_mm / 2 + c > 0.05))
    bad("slot.clearance_mm", "the press fit closes the neck (web " + num(r.web_width_mm) + " mm)");
  if (r.ridge_width_mm > 0 && r.ridge_height_mm > 0 && !(r.ridge_width_mm < r.flange_width_mm)) {
    bad("rail.ridge_width_mm", "expected a ridge narrower than the flange, got " + num(r.ridge_width_mm));
  }
  if (!(s.neck_depth_mm > 0 && s.cap_mm > 0 && s.min_wall_mm > 0))
    bad("slot", "neck_depth_mm, cap_mm and min_wall_mm must be positive");
  if (!(p.min_height_mm > 0 && p.max_height_mm > p.min_height_mm)) {
    bad("pad.max_height_mm", "expected 0 < pad.min_height_mm < pad.max_height_mm, got " + num(p.min_height_mm) +
                                 " and " + num(p.max_height_mm));
  }
}

// The body's faces and the slot's levels in T (no profile yet).
MountGeometry body_levels(const MountTemplate& mount) {
  const RailSpec& r = mount.rail;
  const SlotSpec& s = mount.slot;
  const BodySpec& b = mount.body;
  const double c = s.clearance_mm;
  MountGeometry g;
  g.chamber_floor_y = r.flange_bottom_y_mm - c;
  g.back_y = g.chamber_floor_y - s.neck_depth_mm;
  const bool ridge = r.ridge_width_mm > 0 && r.ridge_height_mm > 0;
  g.slot_roof_y = (ridge ? r.flange_top_y_mm + r.ridge_height_mm : r.flange_top_y_mm) + c;
  g.front_y = g.slot_roof_y + s.min_wall_mm;
  g.min_x = r.centre_x_mm - b.width_mm / 2;
  g.max_x = r.centre_x_mm + b.width_mm / 2;
  g.slot_top_z = r.end_z_mm + c;
  g.top_z = g.slot_top_z + s.cap_mm;
  g.bottom_z = g.top_z - b.length_mm;

  return g;
}

// The body holds the slot with min_wall on each side, and clears the finger behind the rail.
void check_body_fits_slot(const MountTemplate& mount, const MountGeometry& g) {
  const RailSpec& r = mount.rail;
  const SlotSpec& s = mount.slot;
  const BodySpec& b = mount.body;
  const double c = s.clearance_mm;
  const double chamfer_start = r.flange_bottom_y_mm - r.gusset_mm - c * (std::sqrt(2.0) - 1.0);
  if (r.gusset_mm > 0 && !(chamfer_start > g.back_y + 0.05)) {
    bad("slot.neck_depth_mm", "expected a neck deeper than the rail's gussets (" +
                                  num(g.chamber_floor_y - chamfer_start) + " mm), got " + num(s.neck_depth_mm));
  }
  if (!(g.back_y >= r.back_limit_y_mm + std::max(c, 0.0) - 1e-9)) {
    bad("slot.neck_depth_mm", "the tip's back face at y = " + num(g.back_y) +
                                  " mm would touch the finger behind the rail (rail.back_limit_y_mm = " +
                                  num(r.back_limit_y_mm) + " mm plus the clearance); use a smaller neck depth");
  }
  const double side_wall = b.width_mm / 2 - (r.flange_width_mm / 2 + c);
  if (!(side_wall >= s.min_wall_mm - 1e-9)) {
    bad("body.width_mm", "expected a body at least " + num(r.flange_width_mm + 2 * c + 2 * s.min_wall_mm) +
                             " mm wide (slot plus slot.min_wall_mm on each side), got " + num(b.width_mm));
  }
  if (!(b.length_mm > s.cap_mm + 1.0)) {
    bad("body.length_mm", "expected a body longer than the cap plus 1 mm, got " + num(b.length_mm));
  }
}

// Fingertip frame: orthonormal, right-handed, Z^F = +y of T, origin on the body's front.
void check_fingertip_frame(const MountTemplate& mount, const MountGeometry& g) {
  const Eigen::Matrix3d& rotation = mount.fingertip_to_tip.rotation;
  if (!is_rotation(rotation)) {
    bad("fingertip_frame", "x_axis, y_axis and z_axis must be orthonormal unit vectors with x × y = z");
  }
  if (!((rotation.col(2) - Eigen::Vector3d::UnitY()).norm() < 1e-6)) {
    bad("fingertip_frame.z_axis", "expected [0, 1, 0]: the pad normal Z^F must be the body's front normal +y of T");
  }
  const Eigen::Vector3d& o = mount.fingertip_to_tip.translation;
  if (!o.allFinite() || o.x() < g.min_x || o.x() > g.max_x || o.z() < g.bottom_z || o.z() > g.top_z) {
    bad("fingertip_frame.origin_mm", "expected the pad centre on the body's front face (x " + num(g.min_x) + " … " +
                                         num(g.max_x) + ", z " + num(g.bottom_z) + " … " + num(g.top_z) +
                                         " mm), got [" + num(o.x()) + ", " + num(o.y()) + ", " + num(o.z()) + "]");
  }
}

solid_detail::SlotProfileInput slot_profile_input(const MountTemplate& mount) {
  const RailSpec& r = mount.rail;
  solid_detail::SlotProfileInput in;
  in.centre_x = r.centre_x_mm;
  in.web_half = r.web_width_mm / 2;
  in.gusset = r.gusset_mm;
  in.flange_half = r.flange_width_mm / 2;
  in.flange_bottom = r.flange_bottom_y_mm;
  in.flange_top = r.flange_top_y_mm;
  in.ridge_half = r.ridge_width_mm / 2;
  in.ridge_height = r.ridge_height_mm;
  in.clearance = mount.slot.clearance_mm;
  return in;
}

// T in the maker's link frame: a rigid transform (the STL is written through it).
void check_link_frame(const MountTemplate& mount) {
  if (!is_rotation(mount.link_frame.rotation) || !mount.link_frame.translation.allFinite()) {
    bad("link_frame",
        "x_axis, y_axis and z_axis must be orthonormal unit vectors with x × y = z, and origin_mm finite");
  }
  if (!is_rotation(mount.fit.mesh_to_tip.rotation) || !mount.fit.mesh_to_tip.translation.allFinite()) {
    bad("fit.mesh_x_axis", "the fit's mesh axes must be orthonormal unit vectors with x × y = z");
  }
  if (!(std::abs(mount.fit.clearance_mm) < 1.0)) {
    bad("fit.clearance_mm",
        "expected a clearance between -1 and 1 mm (negative: a press fit), got " + num(mount.fit.clearance_mm));
  }
  const Eigen::AlignedBox3d& r = mount.fit.replaced;
  if (!r.isEmpty() && !(r.min().allFinite() && r.max().allFinite()))
    bad("fit.replaced_min_mm", "expected finite corners");
  if (r.isEmpty() && (r.min().allFinite() && r.max().allFinite()) && (r.min().array() > r.max().array()).any() &&
      r.min().x() < 1e300) {
    bad("fit.replaced_min_mm", "expected replaced_min_mm ≤ replaced_max_mm on every axis");
  }
}

// Pad heights and walls of a block mount (it has no rail or slot).
void check_block_lengths(const MountTemplate& mount) {
  const BlockSpec& b = mount.block;
  const PadSpec& p = mount.pad;
  if (!(b.base_centre_mm.allFinite() && b.base_size_mm.allFinite() && b.base_size_mm.minCoeff() > 0)) {
    bad("block.base_size_mm", "expected a finite base centre and three positive sizes (mm)");
  }
  if (!(mount.slot.min_wall_mm > 0 && std::isfinite(mount.slot.min_wall_mm))) {
    bad("slot.min_wall_mm", "expected a positive wall (mm)");
  }
  if (!(p.min_height_mm > 0 && p.max_height_mm > p.min_height_mm && std::isfinite(p.max_height_mm))) {
    bad("pad.max_height_mm", "expected 0 < pad.min_height_mm < pad.max_height_mm, got " + num(p.min_height_mm) +
                                 " and " + num(p.max_height_mm));
  }
  for (const MountBox& box : b.boxes) {
    if (!box.centre_mm.allFinite() || !box.size_mm.allFinite() || !(box.size_mm.minCoeff() > 0) ||
        !is_rotation(box.rotation, false)) {
      bad("block.boxes", "box '" + box.name + "' needs a finite centre, three positive sizes and a rotation");
    }
  }
}

// Every hole is a real cylinder; a hole reaching under the pad leaves min_wall below the front face.
void check_block_holes(const MountTemplate& mount, const MountGeometry& g) {
  for (const MountHole& h : mount.block.holes) {
    const std::string key = "block.holes: '" + h.name + "'";
    if (!(h.start_mm.allFinite() && h.axis.allFinite() && std::abs(h.axis.norm() - 1.0) < 1e-6 && h.diameter_mm > 0 &&
          h.depth_mm > 0 && std::isfinite(h.diameter_mm) && std::isfinite(h.depth_mm))) {
      bad(key, "expected a finite start, a unit axis, and a positive diameter and depth (mm)");
    }
    const bool counterbore = h.counterbore_diameter_mm > 0 || h.counterbore_depth_mm > 0;
    if (counterbore && !(h.counterbore_diameter_mm > h.diameter_mm && h.counterbore_depth_mm > 0 &&
                         h.counterbore_depth_mm < h.depth_mm)) {
      bad(key, "expected counterbore_diameter_mm > diameter_mm and 0 < counterbore_depth_mm < depth_mm, got " +
                   num(h.counterbore_diameter_mm) + " and " + num(h.counterbore_depth_mm));
    }
    const double r = 0.5 * std::max(h.diameter_mm, h.counterbore_diameter_mm);
    const Eigen::Vector3d end = h.start_mm + h.depth_mm * h.axis;
    const double spread = r * std::sqrt(std::max(0.0, 1.0 - h.axis.y() * h.axis.y()));
    const double top = std::max(h.start_mm.y(), end.y()) + spread;
    const bool under_pad =
        std::max(h.start_mm.x(), end.x()) + r > g.min_x && std::min(h.start_mm.x(), end.x()) - r < g.max_x &&
        std::max(h.start_mm.z(), end.z()) + r > g.bottom_z && std::min(h.start_mm.z(), end.z()) - r < g.top_z;
    if (under_pad && top > g.slot_roof_y + 1e-9) {
      bad(key, "reaches y = " + num(top) + " mm under the pad, less than slot.min_wall_mm = " +
                   num(mount.slot.min_wall_mm) + " mm below the base's front face (y = " + num(g.front_y) + " mm)");
    }
  }
}

// A block mount: the base box is the body the pad sits on; boxes and holes are meshed by the solid.
MountGeometry block_geometry(const MountTemplate& mount) {
  check_block_lengths(mount);
  const Eigen::Vector3d lo = mount.block.base_centre_mm - 0.5 * mount.block.base_size_mm;
  const Eigen::Vector3d hi = mount.block.base_centre_mm + 0.5 * mount.block.base_size_mm;
  MountGeometry g;
  g.kind = MountKind::block;
  g.min_x = lo.x(), g.max_x = hi.x();
  g.back_y = lo.y(), g.front_y = hi.y();
  g.bottom_z = lo.z(), g.top_z = hi.z();
  g.slot_top_z = g.top_z;
  // No slot: the "roof" is the deepest a hole may reach under the pad, and the pad block's floor
  // stays above it (solid.cpp), so the base keeps min_wall under the pad everywhere.
  g.slot_roof_y = g.front_y - mount.slot.min_wall_mm;
  g.chamber_floor_y = g.back_y;
  if (!(g.slot_roof_y > g.back_y)) {
    bad("block.base_size_mm", "expected a base thicker (along y) than slot.min_wall_mm = " +
                                  num(mount.slot.min_wall_mm) + " mm, got " + num(g.front_y - g.back_y));
  }
  check_block_holes(mount, g);
  check_fingertip_frame(mount, g);
  g.volume_mm3 = mount.block.base_size_mm.prod();
  return g;
}

}  // namespace

MountGeometry mount_geometry(const MountTemplate& mount) {
  check_link_frame(mount);
  if (mount.kind == MountKind::block) return block_geometry(mount);
  check_template_lengths(mount);
  MountGeometry g = body_levels(mount);
  check_body_fits_slot(mount, g);
  check_fingertip_frame(mount, g);
  g.slot_profile = solid_detail::slot_profile(slot_profile_input(mount), g.back_y);
  g.slot_area_mm2 = 0.5 * solid_detail::twice_signed_area(g.slot_profile);
  if (!(g.slot_area_mm2 > 0)) bad("rail", "the slot profile is empty or not counter-clockwise");
  g.volume_mm3 = (g.max_x - g.min_x) * (g.front_y - g.back_y) * (g.top_z - g.bottom_z) -
                 g.slot_area_mm2 * (g.slot_top_z - g.bottom_z);
  return g;
}

}  // namespace tipforge
