// The geometry of one grasp: context, contact normals and areas, tip bodies, the gripper placement,
// the collision check and the metrics of a planned grasp (finger_metrics, evaluate).

#include "grasp_context.hpp"

#include "plan_internal.hpp"
#include "plan_support.hpp"
#include "tipforge/contact/contact_area.hpp"
#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

namespace tipforge {
namespace plan_detail {
namespace {

BodyInF body_in_fingertip_frame(const PlanTip& tip) {
  BodyInF body;
  if (tip.body_box_tip.isEmpty()) return body;
  body.valid = true;
  body.centre = tip.fingertip_to_tip.apply_inverse(tip.body_box_tip.center());
  body.axes = tip.fingertip_to_tip.rotation.transpose();  // T's axes in F
  body.half = 0.5 * tip.body_box_tip.sizes();
  return body;
}

/// Gripper frame G → object for a grasp with pad offsets δ1, δ2 and the travel that opens the pads
/// to |c1 − c2| − δ1 − δ2: the pads' references sit at c1 + δ1·Z^F1 and c2 + δ2·Z^F2.
std::pair<RigidTransform, double> gripper_placement(const GripperSetup& gripper, const PlanTip& tip1,
                                                    const PlanTip& tip2, const OpeningRange& range, const Grasp& grasp,
                                                    double offset1, double offset2) {
  const Eigen::Vector3d axis = grasp.c2 - grasp.c1;
  const double width = axis.norm();
  const double travel = travel_for_opening(range, width - offset1 - offset2);
  const RigidTransform g1 =
      tip_frame_in_gripper(gripper.model, gripper.configuration, 1, travel) * tip1.fingertip_to_tip;
  const RigidTransform g2 =
      tip_frame_in_gripper(gripper.model, gripper.configuration, 2, travel) * tip2.fingertip_to_tip;
  const Eigen::Vector3d mid_g = 0.5 * (g1.translation + g2.translation);
  RigidTransform pose = frame_from_z_and_y(Eigen::Vector3d::Zero(), grasp.t, axis);
  // frame_from_z_and_y gives (X, Y = axis⊥, Z = t); G wants y = axis, z = t (t ⟂ axis).
  Eigen::Matrix3d r;
  r.col(1) = axis / width;
  r.col(2) = (grasp.t - grasp.t.dot(r.col(1)) * r.col(1)).normalized();
  r.col(0) = r.col(1).cross(r.col(2));
  pose.rotation = r;
  const Eigen::Vector3d mid = 0.5 * (grasp.c1 + grasp.c2) + 0.5 * (offset1 - offset2) * r.col(1);
  pose.translation = mid - r * mid_g;
  return {pose, travel};
}

OrientedBox placed_box(const std::string& name, const RigidTransform& frame, const Eigen::Vector3d& centre,
                       const Eigen::Vector3d& half) {
  OrientedBox box;
  box.name = name;
  box.pose.rotation = frame.rotation;
  box.pose.translation = frame.apply(centre);
  box.half_extents_mm = half;
  return box;
}

OrientedBox placed_box(const std::string& name, const RigidTransform& frame, const GripperBox& box) {
  OrientedBox placed = placed_box(name, frame, box.centre_mm, 0.5 * box.size_mm);
  placed.pose.rotation = frame.rotation * box.rotation;
  return placed;
}

/// Whether some pad grid point of tip `b` (frame fb → object) lies inside the pad block of tip `a`.
bool pads_overlap(const PlanTip& a, const RigidTransform& fa, const PlanTip& b, const RigidTransform& fb,
                  double grid_mm) {
  const int nx = std::max(2, static_cast<int>(std::ceil(b.pad.width_mm / grid_mm)) + 1);
  const int ny = std::max(2, static_cast<int>(std::ceil(b.pad.length_mm / grid_mm)) + 1);
  const RigidTransform b_to_a = fa.inverse() * fb;
  for (int j = 0; j < ny; ++j) {
    const double y = -0.5 * b.pad.length_mm + b.pad.length_mm * j / (ny - 1);
    for (int i = 0; i < nx; ++i) {
      const double x = -0.5 * b.pad.width_mm + b.pad.width_mm * i / (nx - 1);
      const Eigen::Vector3d q = b_to_a.apply(Eigen::Vector3d(x, y, b.height_at(x, y)));
      if (std::abs(q.x()) > 0.5 * a.pad.width_mm || std::abs(q.y()) > 0.5 * a.pad.length_mm) continue;
      if (q.z() >= a.body_front_z_mm && q.z() <= a.height_at(q.x(), q.y())) return true;
    }
  }
  return false;
}

/// Whether a point is inside the closed object: parity of the crossings of a ray.
bool inside_object(const PlanObjectAccess::Structures& object, const Eigen::Vector3d& p) {
  if (!object.closed) return false;
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5377, 0.6123, 0.5797).normalized();
  const std::vector<LineHit> hits = object.tree->line_intersections(p, dir);
  std::size_t ahead = 0;
  for (const LineHit& h : hits) ahead += h.t > 0 ? 1 : 0;
  return ahead % 2 == 1;
}

void validate(const PlanOptions& o, const PlanTip& tip1, const PlanTip& tip2) {
  const auto fail = [](const std::string& m) { throw InvalidInput("plan: " + m); };
  if (o.levels < 1 || o.levels > 10) fail("levels (L) expected in 1 … 10, got " + std::to_string(o.levels));
  if (o.iterations < 2 || o.iterations > 200) {
    fail("iterations (iter) expected in 2 … 200, got " + std::to_string(o.iterations));
  }
  if (!(o.kappa >= 1 && o.kappa <= 100)) fail("kappa expected in [1, 100], got " + num(o.kappa));
  if (!(o.antipodal_tolerance >= 0 && o.antipodal_tolerance <= 2)) {
    fail("antipodal_tolerance (epsilon) expected in [0, 2], got " + num(o.antipodal_tolerance));
  }
  if (o.centre_count < 1 || o.centre_count > 1000) {
    fail("centres expected in 1 … 1000, got " + std::to_string(o.centre_count));
  }
  if (o.restarts < 0 || o.restarts > 100) fail("restarts expected in 0 … 100, got " + std::to_string(o.restarts));
  // Each level of each attempt samples centres × iter² lines of iter rotations each; the default
  // (3 × 10³ × 3 levels × 3 attempts = 27,000) takes seconds, 200 iterations with 1000 centres
  // would be 8·10⁹ samples per level (and 11 GB of line tasks): bound the work before starting.
  const double samples = static_cast<double>(o.restarts + 1) * o.levels * o.centre_count *
                         std::pow(static_cast<double>(o.iterations), 3.0);
  if (samples > max_search_samples) {
    fail("the search would sample (restarts + 1) × levels × centres × iterations³ = " + num(samples) +
         " grasps, more than the limit of " + num(max_search_samples) +
         " (about a minute); lower --iterations, --centres, --levels or restarts");
  }
  if (!(o.centre_spread >= 0 && o.centre_spread <= 1))
    fail("centre_spread expected in [0, 1], got " + num(o.centre_spread));
  if (!(o.normal_radius_mm > 0 && std::isfinite(o.normal_radius_mm))) {
    fail("normal_radius_mm expected > 0, got " + num(o.normal_radius_mm));
  }
  if (!(o.min_area_fraction >= 0 && o.min_area_fraction <= 1)) {
    fail("min_area_fraction expected in [0, 1], got " + num(o.min_area_fraction));
  }
  if (o.ranked_candidates < 1) fail("ranked_candidates expected ≥ 1, got " + std::to_string(o.ranked_candidates));
  if (!(o.pad_press_mm >= 0))
    fail("pad_press_mm expected ≥ 0 (∞ for the least-squares offset), got " + num(o.pad_press_mm));
  if (o.placement != PadPlacement::pressed && o.placement != PadPlacement::contact_point) {
    fail("placement expected pressed or contact_point");
  }
  if (!(o.contact_tolerance_mm >= 0 && std::isfinite(o.contact_tolerance_mm))) {
    fail("contact_tolerance_mm expected ≥ 0, got " + num(o.contact_tolerance_mm));
  }
  if (!(o.contact_grid_mm >= 0.05 && o.contact_grid_mm <= 10)) {
    fail("contact_grid_mm expected in [0.05, 10], got " + num(o.contact_grid_mm));
  }
  if (!tip1.index || !tip2.index) fail("a tip was not built by a plan_tip builder (no search index)");
  if (tip1.depth_mm != tip2.depth_mm || tip1.pad.width_mm != tip2.pad.width_mm ||
      tip1.pad.length_mm != tip2.pad.length_mm) {
    fail("tips " + tip1.name + " and " + tip2.name + " have different pads (" + num(tip1.pad.width_mm) + " × " +
         num(tip1.pad.length_mm) + " × " + num(tip1.depth_mm) + " vs " + num(tip2.pad.width_mm) + " × " +
         num(tip2.pad.length_mm) + " × " + num(tip2.depth_mm) + " mm); expected one pad size for both");
  }
}

}  // namespace

/// Contact normal at c facing a finger whose pad normal is `z`: mean of the cloud normals within
/// the radius that face the pad (n·z < 0), else `fallback`.
Eigen::Vector3d contact_normal(const GraspContext& ctx, const Eigen::Vector3d& c, const Eigen::Vector3d& z,
                               const Eigen::Vector3d& fallback) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  ctx.object->grid.for_each_within(c, ctx.options->normal_radius_mm,
                                   [&](const Eigen::Vector3d&, const Eigen::Vector3d& n) {
                                     if (n.dot(z) < 0) sum += n;
                                   });
  const double norm = sum.norm();
  return norm > 1e-12 ? Eigen::Vector3d(sum / norm) : fallback;
}

Neighbourhood gather(const GraspContext& ctx, const Eigen::Vector3d& c, const Eigen::Vector3d& axis) {
  Neighbourhood out;
  const double hz = 0.5 * ctx.box.depth_mm;
  const double r2 = ctx.radius * ctx.radius;
  ctx.object->grid.for_each_within(c, ctx.reach, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    const Eigen::Vector3d o = p - c;
    const double z = o.dot(axis);
    out.offsets.push_back(o);
    out.along.push_back(z);
    if (!(n.dot(axis) < 0.0) || o.squaredNorm() > r2) return;
    if (std::abs(z) > hz) return;
    out.area.push_back(static_cast<std::uint32_t>(out.offsets.size() - 1));
    out.z.push_back(z);
  });
  return out;
}

/// The contact area of eq. 1–2 from a neighbourhood in the frame (X, Y, axis).
void area_in_frame(const GraspContext& ctx, const Neighbourhood& hood, const Eigen::Vector3d& x_axis,
                   const Eigen::Vector3d& y_axis, std::vector<Eigen::Vector3d>& area) {
  area.clear();
  const double hx = 0.5 * ctx.box.width_mm;
  const double hy = 0.5 * ctx.box.length_mm;
  for (std::size_t k = 0; k < hood.area.size(); ++k) {
    const Eigen::Vector3d& o = hood.offsets[hood.area[k]];
    const double x = x_axis.dot(o);
    if (std::abs(x) > hx) continue;
    const double y = y_axis.dot(o);
    if (std::abs(y) > hy) continue;
    area.emplace_back(x, y, hood.z[k]);
  }
}

/// How deep the neighbourhood's cloud points reach into a tip's body placed with pad offset
/// `offset` (mm below the body's front face; negative when none is inside). A point inside is a cheap, exact collision
/// proof: the points are on the object's surface. Stops at the first point inside unless `deepest` is asked for.
double body_depth(const Neighbourhood& hood, const RigidTransform& frame, const BodyInF& body, double offset,
                  bool deepest) {
  if (!body.valid) return -1.0;
  const Eigen::Matrix3d to_body = body.axes.transpose() * frame.rotation.transpose();
  // The tip sits `offset` along Z^F from the contact frame.
  const Eigen::Vector3d shift = body.axes.transpose() * (body.centre + Eigen::Vector3d(0, 0, offset));
  // A point inside the body lies within the body's extent along Z^F, whatever θ: its support
  // Σ|axes(z, i)|·half_i about the centre. That slab test on the precomputed (p − c)·Z^F rejects
  // most of the neighbourhood before the full test (the margin covers Z^F against the hood's axis).
  const double slab_centre = body.centre.z() + offset;
  const double slab_half = body.axes.row(2).cwiseAbs().dot(body.half) + 1e-6;
  double depth = -1.0;
  for (std::size_t k = 0; k < hood.offsets.size(); ++k) {
    if (std::abs(hood.along[k] - slab_centre) > slab_half) continue;
    const Eigen::Vector3d q = to_body * hood.offsets[k] - shift;
    if (std::abs(q.x()) <= body.half.x() && std::abs(q.y()) <= body.half.y() && std::abs(q.z()) <= body.half.z()) {
      depth = std::max(depth, body.half.y() - q.y());  // T's y is the body's front normal
      if (!deepest) return depth;
    }
  }
  return depth;
}

CollisionReport check_collision(const GraspContext& ctx, const Grasp& grasp, double offset1, double offset2,
                                bool want_depth) {
  CollisionReport report;
  if (ctx.gripper == nullptr || !ctx.options->check_collisions) return report;
  report.checked = true;
  const auto [pose, travel] = gripper_placement(*ctx.gripper, *ctx.tip1, *ctx.tip2, ctx.range, grasp, offset1, offset2);
  const std::vector<OrientedBox> pieces = gripper_pieces(*ctx.gripper, *ctx.tip1, *ctx.tip2, pose, travel);
  report.pieces = pieces.size() + 1;
  for (const OrientedBox& piece : pieces) {
    const BoxCollision hit = ctx.object->collision->test(piece, want_depth);
    if (hit.intersects || inside_object(*ctx.object, piece.pose.translation)) {
      report.collides = true;
      report.piece = piece.name + (hit.intersects ? "" : " (inside the object)");
      report.depth_mm = hit.depth_mm;
      return report;
    }
  }
  const RigidTransform f1 = pose * tip_frame_in_gripper(ctx.gripper->model, ctx.gripper->configuration, 1, travel) *
                            ctx.tip1->fingertip_to_tip;
  const RigidTransform f2 = pose * tip_frame_in_gripper(ctx.gripper->model, ctx.gripper->configuration, 2, travel) *
                            ctx.tip2->fingertip_to_tip;
  if (pads_overlap(*ctx.tip1, f1, *ctx.tip2, f2, ctx.options->contact_grid_mm) ||
      pads_overlap(*ctx.tip2, f2, *ctx.tip1, f1, ctx.options->contact_grid_mm)) {
    report.collides = true;
    report.piece = "tips (the two pads meet each other)";
  }
  return report;
}

GraspContext make_context(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2,
                          const GripperSetup* gripper, const PlanOptions& options) {
  validate(options, tip1, tip2);
  GraspContext ctx;
  ctx.object = &PlanObjectAccess::of(object);
  ctx.tip1 = &tip1;
  ctx.tip2 = &tip2;
  ctx.gripper = gripper;
  ctx.options = &options;
  ctx.box = PadBox{tip1.pad.width_mm, tip1.pad.length_mm, tip1.depth_mm};
  ctx.radius = 0.5 * std::sqrt(ctx.box.width_mm * ctx.box.width_mm + ctx.box.length_mm * ctx.box.length_mm +
                               ctx.box.depth_mm * ctx.box.depth_mm);
  ctx.reach = ctx.radius;
  if (gripper != nullptr && options.check_collisions) {
    ctx.body1 = body_in_fingertip_frame(tip1);
    ctx.body2 = body_in_fingertip_frame(tip2);
    for (const BodyInF* body : {&ctx.body1, &ctx.body2}) {
      if (body->valid) ctx.reach = std::max(ctx.reach, body->centre.norm() + body->half.norm());
    }
  }
  const double full = tip1.pad.width_mm * tip1.pad.length_mm / (object.sampling_mm() * object.sampling_mm());
  ctx.min_points = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options.min_area_fraction * full)));
  if (gripper != nullptr) {
    ctx.range = opening_range(gripper->model, gripper->configuration, tip1.fingertip_to_tip, tip2.fingertip_to_tip);
  }
  if (gripper == nullptr && (!options.min_opening_mm || !options.max_opening_mm)) {
    throw InvalidInput("plan: without a gripper model, both min_opening_mm (Ω1) and max_opening_mm (Ω2) must be set");
  }
  if (options.min_opening_mm) ctx.range.min_mm = *options.min_opening_mm;
  if (options.max_opening_mm) ctx.range.max_mm = *options.max_opening_mm;
  ctx.omega1 = ctx.range.min_mm;
  ctx.omega2 = ctx.range.max_mm;
  const auto [lo1, hi1] =
      options.placement == PadPlacement::contact_point ? std::pair<double, double>{0.0, 0.0} : pad_offset_bounds(tip1);
  const auto [lo2, hi2] =
      options.placement == PadPlacement::contact_point ? std::pair<double, double>{0.0, 0.0} : pad_offset_bounds(tip2);
  ctx.line_min = ctx.omega1 + lo1 + lo2;
  ctx.line_max = ctx.omega2 + hi1 + hi2;
  if (!(std::isfinite(ctx.omega1) && std::isfinite(ctx.omega2) && ctx.omega1 >= 0 && ctx.omega2 >= ctx.omega1)) {
    throw InvalidInput("plan: expected an opening range 0 ≤ Ω1 ≤ Ω2, got " + num(ctx.omega1) + " … " + num(ctx.omega2) +
                       " mm");
  }
  return ctx;
}

namespace {

/// γ and the residuals (placed_residuals) of a tip placed at pad offset δ on its area.
void area_residuals(const PlanTip& tip, const std::vector<Eigen::Vector3d>& area, double offset, PlannedFinger& out) {
  if (area.empty()) return;
  out.gamma_mm2 = gamma(tip, area, offset);
  const PlacedResiduals r = placed_residuals(tip, area, offset);
  out.supported_area_points = r.supported_points;
  out.residual_rms_mm = r.rms_mm;
  out.residual_max_mm = r.max_mm;
  out.shape_rms_mm = r.shape_rms_mm;
}

/// Penetration: object points in the footprint between the body's front face and S (both moved by δ).
double pad_penetration(const GraspContext& ctx, const PlanTip& tip, const PlannedFinger& finger, double offset) {
  const double hx = 0.5 * tip.pad.width_mm;
  const double hy = 0.5 * tip.pad.length_mm;
  const double front = tip.body_front_z_mm + offset;
  const double reach = std::max(std::abs(front), std::abs(tip.max_height() + offset));
  double penetration = 0;
  ctx.object->grid.for_each_within(finger.contact, std::sqrt(hx * hx + hy * hy + reach * reach),
                                   [&](const Eigen::Vector3d& p, const Eigen::Vector3d&) {
                                     const Eigen::Vector3d q = finger.frame.apply_inverse(p);
                                     if (std::abs(q.x()) > hx || std::abs(q.y()) > hy || q.z() < front) return;
                                     penetration = std::max(penetration, tip.height_at(q.x(), q.y()) + offset - q.z());
                                   });
  return penetration;
}

/// Contact fraction (pad grid nodes within the contact tolerance of the surface / all nodes) and
/// the designed contact fraction (of those nodes, the share on the tip's support).
std::pair<double, double> contact_fractions(const GraspContext& ctx, const PlanTip& tip, const RigidTransform& frame,
                                            double offset) {
  const double hx = 0.5 * tip.pad.width_mm;
  const double hy = 0.5 * tip.pad.length_mm;
  const double g = ctx.options->contact_grid_mm;
  const int nx = std::max(2, static_cast<int>(std::ceil(tip.pad.width_mm / g - 1e-9)) + 1);
  const int ny = std::max(2, static_cast<int>(std::ceil(tip.pad.length_mm / g - 1e-9)) + 1);
  std::size_t near = 0;
  std::size_t designed = 0;
  for (int j = 0; j < ny; ++j) {
    const double y = -hy + tip.pad.length_mm * j / (ny - 1);
    for (int i = 0; i < nx; ++i) {
      const double x = -hx + tip.pad.width_mm * i / (nx - 1);
      const Eigen::Vector3d q = frame.apply(Eigen::Vector3d(x, y, tip.height_at(x, y) + offset));
      if (ctx.object->tree->closest_point(q).distance > ctx.options->contact_tolerance_mm) continue;
      ++near;
      if (tip.on_support(x, y)) ++designed;
    }
  }
  const double share = near > 0 ? static_cast<double>(designed) / static_cast<double>(near) : 0.0;
  return {static_cast<double>(near) / static_cast<double>(nx * ny), share};
}

/// Per-finger metrics of a grasp: `tip` on finger `finger` (1 at c1, 2 at c2).
PlannedFinger finger_metrics(const GraspContext& ctx, const PlanTip& tip, int finger, const Grasp& grasp) {
  PlannedFinger out;
  out.finger = finger;
  out.tip = tip.name;
  out.frame = fingertip_frame(grasp, finger);
  out.contact = finger == 1 ? grasp.c1 : grasp.c2;
  const Eigen::Vector3d z = out.frame.rotation.col(2);
  const ClosestPoint closest = ctx.object->tree->closest_point(out.contact);
  out.normal = contact_normal(ctx, out.contact, z, closest.normal);
  const ContactArea area = extract_contact_area(ctx.object->cloud, out.frame, ctx.box);
  out.area_points = area.size();
  const double offset = pad_offset(tip, area.points, ctx.options->placement, ctx.options->pad_press_mm);
  out.pad_offset_mm = offset;
  area_residuals(tip, area.points, offset, out);
  out.penetration_mm = pad_penetration(ctx, tip, out, offset);
  std::tie(out.contact_fraction, out.designed_contact_fraction) = contact_fractions(ctx, tip, out.frame, offset);
  return out;
}

}  // namespace

GraspPlan evaluate(const GraspContext& ctx, const Grasp& grasp) {
  GraspPlan plan;
  plan.tips = {ctx.tip1->name, ctx.tip2->name};
  plan.grasp = grasp;
  plan.range = ctx.range;
  plan.width_mm = (grasp.c2 - grasp.c1).norm();
  plan.fingers[0] = finger_metrics(ctx, *ctx.tip1, 1, grasp);
  plan.fingers[1] = finger_metrics(ctx, *ctx.tip2, 2, grasp);
  const double offset1 = plan.fingers[0].pad_offset_mm;
  const double offset2 = plan.fingers[1].pad_offset_mm;
  plan.pad_opening_mm = plan.width_mm - offset1 - offset2;
  plan.grasp.n1 = plan.fingers[0].normal;
  plan.grasp.n2 = plan.fingers[1].normal;
  plan.antipodal = (plan.grasp.n1 + plan.grasp.n2).norm();
  plan.antipodal_tolerance = ctx.options->antipodal_tolerance;
  plan.cost_mm2 = plan.fingers[0].gamma_mm2 + plan.fingers[1].gamma_mm2;
  if (ctx.gripper != nullptr) {
    const auto [pose, travel] =
        gripper_placement(*ctx.gripper, *ctx.tip1, *ctx.tip2, ctx.range, grasp, offset1, offset2);
    plan.gripper_pose = pose;
    plan.finger_travel_mm = travel;
  }
  const Stopwatch watch;
  plan.collision = check_collision(ctx, grasp, offset1, offset2, true);
  plan.diagnostics.timings.collision_s = watch.seconds();
  const bool reachable = ctx.omega1 <= plan.pad_opening_mm && plan.pad_opening_mm <= ctx.omega2 &&
                         plan.antipodal <= ctx.options->antipodal_tolerance;
  plan.feasible =
      reachable && !plan.collision.collides && plan.fingers[0].area_points > 0 && plan.fingers[1].area_points > 0;
  if (!reachable) {
    plan.reason = "the grasp violates eq. 11: pad opening " + num(plan.pad_opening_mm) + " mm (width " +
                  num(plan.width_mm) + " mm, pad offsets " + num(offset1) + ", " + num(offset2) +
                  " mm; Ω1 … Ω2 = " + num(ctx.omega1) + " … " + num(ctx.omega2) +
                  " mm), |n1 + n2| = " + num(plan.antipodal) + " (ε = " + num(ctx.options->antipodal_tolerance) + ")";
  } else if (plan.collision.collides) {
    plan.reason = "the grasp collides: " + plan.collision.piece;
  } else if (!plan.feasible) {
    plan.reason = "a contact area is empty";
  }
  return plan;
}

}  // namespace plan_detail

std::vector<OrientedBox> gripper_pieces(const GripperSetup& gripper, const PlanTip& tip1, const PlanTip& tip2,
                                        const RigidTransform& gripper_pose, double finger_travel_mm) {
  std::vector<OrientedBox> pieces;
  const FingerType& fingers = finger_type(gripper.model, gripper.configuration);
  for (int finger = 1; finger <= 2; ++finger) {
    const PlanTip& tip = finger == 1 ? tip1 : tip2;
    const RigidTransform t =
        gripper_pose * tip_frame_in_gripper(gripper.model, gripper.configuration, finger, finger_travel_mm);
    const std::string prefix = "finger " + std::to_string(finger) + ": ";
    if (!tip.body_box_tip.isEmpty()) {
      pieces.push_back(plan_detail::placed_box(prefix + "tip " + tip.name + " body", t, tip.body_box_tip.center(),
                                               0.5 * tip.body_box_tip.sizes()));
    }
    for (const GripperBox& box : fingers.boxes) pieces.push_back(plan_detail::placed_box(prefix + box.name, t, box));
    // A four-bar's knuckles turn with the opening (empty for a prismatic gripper).
    for (const PlacedGripperBox& link : linkage_boxes(gripper.model, finger, finger_travel_mm)) {
      pieces.push_back(plan_detail::placed_box(prefix + link.name, gripper_pose * link.frame, link.box));
    }
  }
  for (const GripperBox& box : gripper.model.base_boxes) {
    pieces.push_back(plan_detail::placed_box("base: " + box.name, gripper_pose, box));
  }
  return pieces;
}

}  // namespace tipforge
