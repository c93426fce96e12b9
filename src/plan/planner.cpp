// Hierarchical grasp planning (paper §V, Algorithm 2) with the finger swap, lazy collision checks
// and the contact metrics of a planned grasp.

#include "tipforge/plan/planner.hpp"

#include "plan_internal.hpp"
#include "tipforge/contact/contact_area.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/mesh_report.hpp"
#include "tipforge/geometry/aabb_tree.hpp"
#include "tipforge/geometry/sampling.hpp"
#include "tipforge/plan/collision.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

namespace tipforge {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double inf = std::numeric_limits<double>::infinity();
/// Lines per chunk: the pruning bound is refreshed between chunks (fixed, so results do not depend
/// on the thread count).
constexpr std::size_t chunk_lines = 16;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

unsigned thread_count(unsigned requested) {
  return requested == 0 ? std::max(1U, std::thread::hardware_concurrency()) : requested;
}

/// Runs fn(i) for i in [0, n) on up to `threads` threads; rethrows the first exception.
template <class F>
void parallel_for(std::size_t n, unsigned threads, F&& fn) {
  if (threads <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    try {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= n) return;
        fn(i);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(n);
    }
  };
  std::vector<std::thread> pool;
  const auto count = static_cast<unsigned>(std::min<std::size_t>(threads, n));
  pool.reserve(count - 1);
  for (unsigned k = 1; k < count; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// Portable uniform double in [0, 1) from a 64-bit generator (std distributions differ between
/// standard libraries).
double unit_random(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

std::vector<double> linspace(double lo, double hi, int n) {
  if (n == 1) return {0.5 * (lo + hi)};
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) v.push_back(lo + (hi - lo) * k / (n - 1));
  return v;
}

Eigen::Vector3d direction(double alpha, double beta) {
  return {std::cos(beta) * std::cos(alpha), std::cos(beta) * std::sin(alpha), std::sin(beta)};
}

/// t(θ) = cos θ·e_β + sin θ·e_α, orthogonal to d(α, β).
Eigen::Vector3d pointing(double alpha, double beta, double theta) {
  const Eigen::Vector3d e_alpha(-std::sin(alpha), std::cos(alpha), 0.0);
  const Eigen::Vector3d e_beta(-std::sin(beta) * std::cos(alpha), -std::sin(beta) * std::sin(alpha), std::cos(beta));
  return std::cos(theta) * e_beta + std::sin(theta) * e_alpha;
}

/// The cloud binned in a uniform grid, points stored cell by cell (index order within a cell).
struct CloudGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cell = 5.0;
  std::array<int, 3> n{1, 1, 1};
  std::vector<std::uint32_t> start;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;

  void build(const PointCloud& cloud, double cell_mm) {
    cell = cell_mm;
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : cloud.points) box.extend(p);
    origin = box.min();
    const Eigen::Vector3d size = box.max() - box.min();
    for (std::size_t a = 0; a < 3; ++a) {
      n[a] = std::max(1, static_cast<int>(std::ceil(size[static_cast<Eigen::Index>(a)] / cell + 1e-9)));
    }
    while (static_cast<double>(n[0]) * n[1] * n[2] > 8e6) {
      cell *= 1.5;
      for (std::size_t a = 0; a < 3; ++a) {
        n[a] = std::max(1, static_cast<int>(std::ceil(size[static_cast<Eigen::Index>(a)] / cell + 1e-9)));
      }
    }
    const std::size_t cells = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    std::vector<std::uint32_t> index(cloud.size());
    std::vector<std::uint32_t> counts(cells + 1, 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      index[i] = static_cast<std::uint32_t>(flat_cell(cloud.points[i]));
      ++counts[index[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) counts[c + 1] += counts[c];
    start = counts;
    points.resize(cloud.size());
    normals.resize(cloud.size());
    std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::uint32_t slot = fill[index[i]]++;
      points[slot] = cloud.points[i];
      normals[slot] = cloud.normals[i];
    }
  }
  [[nodiscard]] int axis_cell(double v, std::size_t a) const {
    const double f = std::floor((v - origin[static_cast<Eigen::Index>(a)]) / cell);
    return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(n[a] - 1)));
  }
  [[nodiscard]] std::size_t flat_cell(const Eigen::Vector3d& p) const {
    return (static_cast<std::size_t>(axis_cell(p.z(), 2)) * n[1] + axis_cell(p.y(), 1)) * n[0] + axis_cell(p.x(), 0);
  }
  /// Calls fn(point, normal) for every point within `radius` of `c`, in a fixed order.
  template <class F>
  void for_each_within(const Eigen::Vector3d& c, double radius, F&& fn) const {
    const double r2 = radius * radius;
    const int i0 = axis_cell(c.x() - radius, 0), i1 = axis_cell(c.x() + radius, 0);
    const int j0 = axis_cell(c.y() - radius, 1), j1 = axis_cell(c.y() + radius, 1);
    const int k0 = axis_cell(c.z() - radius, 2), k1 = axis_cell(c.z() + radius, 2);
    for (int k = k0; k <= k1; ++k) {
      for (int j = j0; j <= j1; ++j) {
        const std::size_t row = (static_cast<std::size_t>(k) * n[1] + j) * n[0];
        for (std::size_t s = start[row + i0]; s < start[row + i1 + 1]; ++s) {
          if ((points[s] - c).squaredNorm() <= r2) fn(points[s], normals[s]);
        }
      }
    }
  }
};

}  // namespace

struct PlanObject::Impl {
  std::string name;
  TriangleMesh mesh;
  std::unique_ptr<AabbTree> tree;
  std::unique_ptr<CollisionMesh> collision;
  PointCloud cloud;
  CloudGrid grid;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d box;
  bool closed = false;
  double sampling_mm = 1;
  double seconds = 0;
};

PlanObject::PlanObject(TriangleMesh mesh, std::string name, const PlanObjectOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const Clock::time_point start = Clock::now();
  Impl& m = *impl_;
  m.name = std::move(name);
  m.mesh = std::move(mesh);
  m.tree = std::make_unique<AabbTree>(m.mesh);
  m.collision = std::make_unique<CollisionMesh>(m.mesh);
  SamplingOptions sampling;
  sampling.spacing_mm = options.sampling_mm;
  sampling.seed = options.seed;
  sampling.threads = options.threads;
  m.cloud = sample_surface(m.mesh, sampling);
  m.sampling_mm = options.sampling_mm;
  m.grid.build(m.cloud, 5.0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : m.cloud.points) sum += p;
  m.centroid = sum / static_cast<double>(m.cloud.size());
  m.box = bounding_box(m.mesh);
  m.closed = report_mesh(m.mesh).closed;
  m.seconds = seconds_since(start);
}

PlanObject::~PlanObject() = default;
PlanObject::PlanObject(PlanObject&& other) noexcept = default;
PlanObject& PlanObject::operator=(PlanObject&& other) noexcept = default;
const std::string& PlanObject::name() const {
  return impl_->name;
}
const TriangleMesh& PlanObject::mesh() const {
  return impl_->mesh;
}
const PointCloud& PlanObject::cloud() const {
  return impl_->cloud;
}
Eigen::Vector3d PlanObject::centroid() const {
  return impl_->centroid;
}
bool PlanObject::closed() const {
  return impl_->closed;
}
double PlanObject::sampling_mm() const {
  return impl_->sampling_mm;
}
double PlanObject::preparation_seconds() const {
  return impl_->seconds;
}

namespace {

/// A tip's body box expressed in its fingertip frame F: centre, axes (columns) and half extents.
struct BodyInF {
  bool valid = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

BodyInF body_in_fingertip_frame(const PlanTip& tip) {
  BodyInF body;
  if (tip.body_box_tip.isEmpty()) return body;
  body.valid = true;
  body.centre = tip.fingertip_to_tip.apply_inverse(tip.body_box_tip.center());
  body.axes = tip.fingertip_to_tip.rotation.transpose();  // T's axes in F
  body.half = 0.5 * tip.body_box_tip.sizes();
  return body;
}

/// Everything one plan_grasp call needs besides the object.
struct Context {
  const PlanObject::Impl* object = nullptr;
  const PlanTip* tip1 = nullptr;
  const PlanTip* tip2 = nullptr;
  const GripperSetup* gripper = nullptr;
  const PlanOptions* options = nullptr;
  PadBox box;
  double radius = 0;  // of the sphere around the cuboid
  double reach = 0;   // neighbourhood radius: the cuboid's sphere, or the bodies' reach
  BodyInF body1;      // tip1's body in its fingertip frame
  BodyInF body2;      // tip2's body
  std::size_t min_points = 1;
  double omega1 = 0;
  double omega2 = 0;
  /// Eq. 11 for a line: Ω1 ≤ |c1 − c2| − (δ at c1 + δ at c2) ≤ Ω2 can hold for some pad offsets the
  /// two tips allow (pad_offset_bounds) when line_min ≤ |c1 − c2| ≤ line_max.
  double line_min = 0;
  double line_max = 0;
  OpeningRange range;
};

/// Contact normal at c facing a finger whose pad normal is `z`: mean of the cloud normals within
/// the radius that face the pad (n·z < 0), else `fallback`.
Eigen::Vector3d contact_normal(const Context& ctx, const Eigen::Vector3d& c, const Eigen::Vector3d& z,
                               const Eigen::Vector3d& fallback) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  ctx.object->grid.for_each_within(c, ctx.options->normal_radius_mm,
                                   [&](const Eigen::Vector3d&, const Eigen::Vector3d& n) {
                                     if (n.dot(z) < 0) sum += n;
                                   });
  const double norm = sum.norm();
  return norm > 1e-12 ? Eigen::Vector3d(sum / norm) : fallback;
}

/// One candidate of the search.
struct Candidate {
  double cost = inf;
  int level = 0;
  int centre = 0;
  std::size_t task = 0;
  int theta_index = 0;
  double alpha = 0;
  double beta = 0;
  double theta = 0;
  bool swapped = false;
  Grasp grasp;         // reported orientation: tip1 at grasp.c1
  double offset1 = 0;  // δ of tip1 (at grasp.c1)
  double offset2 = 0;  // δ of tip2
  bool checked = false;
  CollisionReport collision;
  double severity = 0;  // colliding: depth into a tip body (mm), or severity_other + cost for other pieces
};

/// Severity of a collision with a finger, knuckle, base or the other tip (worse than any tip-body depth).
constexpr double severity_other = 1e6;

bool before(const Candidate& a, const Candidate& b) {
  if (a.cost != b.cost) return a.cost < b.cost;
  if (a.level != b.level) return a.level < b.level;
  if (a.centre != b.centre) return a.centre < b.centre;
  if (a.task != b.task) return a.task < b.task;
  return a.theta_index < b.theta_index;
}

/// Order of colliding candidates for the next level's centre: shallowest first, then the usual order.
bool less_severe(const Candidate& a, const Candidate& b) {
  if (a.severity != b.severity) return a.severity < b.severity;
  return before(a, b);
}

struct LineTask {
  int centre = 0;
  double alpha = 0;
  double beta = 0;
  std::vector<double> thetas;
};

struct LineResult {
  SearchedLine line;
  std::vector<Candidate> candidates;  // collision-free, cost within the bound
  std::optional<Candidate> best_colliding;
  std::size_t evaluated = 0;
  std::size_t pruned = 0;
  std::size_t checks = 0;
  std::size_t collided = 0;
  std::size_t outside = 0;    // candidates whose pad opening missed Ω1 … Ω2
  double min_opening = inf;   // narrowest pad opening of a candidate
  double max_opening = -inf;  // widest
  double collision_seconds = 0;
};

/// Neighbourhood of a contact: offsets p − c of every cloud point within the search radius (the
/// cuboid's sphere, or the tip bodies' reach when collisions are checked), and the indices and z of
/// those that may belong to a contact area (facing the pad, |z| ≤ h/2, inside the cuboid's sphere).
struct Neighbourhood {
  std::vector<Eigen::Vector3d> offsets;
  std::vector<std::uint32_t> area;
  std::vector<double> z;
};

Neighbourhood gather(const Context& ctx, const Eigen::Vector3d& c, const Eigen::Vector3d& axis) {
  Neighbourhood out;
  const double hz = 0.5 * ctx.box.depth_mm;
  const double r2 = ctx.radius * ctx.radius;
  ctx.object->grid.for_each_within(c, ctx.reach, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    const Eigen::Vector3d o = p - c;
    out.offsets.push_back(o);
    if (!(n.dot(axis) < 0.0) || o.squaredNorm() > r2) return;
    const double z = o.dot(axis);
    if (std::abs(z) > hz) return;
    out.area.push_back(static_cast<std::uint32_t>(out.offsets.size() - 1));
    out.z.push_back(z);
  });
  return out;
}

/// The contact area of eq. 1–2 from a neighbourhood in the frame (X, Y, axis).
void area_in_frame(const Context& ctx, const Neighbourhood& hood, const Eigen::Vector3d& x_axis,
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
  double depth = -1.0;
  for (const Eigen::Vector3d& o : hood.offsets) {
    const Eigen::Vector3d q = to_body * o - shift;
    if (std::abs(q.x()) <= body.half.x() && std::abs(q.y()) <= body.half.y() && std::abs(q.z()) <= body.half.z()) {
      depth = std::max(depth, body.half.y() - q.y());  // T's y is the body's front normal
      if (!deepest) return depth;
    }
  }
  return depth;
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
bool inside_object(const PlanObject::Impl& object, const Eigen::Vector3d& p) {
  if (!object.closed) return false;
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5377, 0.6123, 0.5797).normalized();
  const std::vector<LineHit> hits = object.tree->line_intersections(p, dir);
  std::size_t ahead = 0;
  for (const LineHit& h : hits) ahead += h.t > 0 ? 1 : 0;
  return ahead % 2 == 1;
}

CollisionReport check_collision(const Context& ctx, const Grasp& grasp, double offset1, double offset2,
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

LineResult run_line(const Context& ctx, const LineTask& task, const Eigen::Vector3d& centre, double bound,
                    bool have_free, int level, std::size_t task_index) {
  LineResult out;
  out.line.centre = task.centre;
  out.line.alpha_rad = task.alpha;
  out.line.beta_rad = task.beta;
  const Eigen::Vector3d d = direction(task.alpha, task.beta);
  const std::vector<LineHit> hits = ctx.object->tree->line_intersections(centre, d);
  if (hits.size() < 2) return out;
  const Eigen::Vector3d c1 = hits.front().point;
  const Eigen::Vector3d c2 = hits.back().point;
  const double width = (c2 - c1).norm();
  if (!(width > 0)) return out;
  out.line.hit = true;
  out.line.c1 = c1;
  out.line.c2 = c2;
  out.line.width_mm = width;
  const Eigen::Vector3d z1 = (c2 - c1) / width;
  const Eigen::Vector3d n1 = contact_normal(ctx, c1, z1, hits.front().normal);
  const Eigen::Vector3d n2 = contact_normal(ctx, c2, -z1, hits.back().normal);
  out.line.antipodal = (n1 + n2).norm();
  out.line.reachable =
      ctx.line_min <= width && width <= ctx.line_max && out.line.antipodal <= ctx.options->antipodal_tolerance;
  if (!out.line.reachable) return out;

  const Neighbourhood hood1 = gather(ctx, c1, z1);
  const Neighbourhood hood2 = gather(ctx, c2, -z1);
  if (hood1.area.size() < ctx.min_points || hood2.area.size() < ctx.min_points) return out;
  const bool same_tip = ctx.tip1 == ctx.tip2;
  std::vector<Eigen::Vector3d> area1;
  std::vector<Eigen::Vector3d> area2;
  for (std::size_t k = 0; k < task.thetas.size(); ++k) {
    const Eigen::Vector3d t = pointing(task.alpha, task.beta, task.thetas[k]);
    const RigidTransform f1 = frame_from_z_and_y(c1, z1, t);
    const RigidTransform f2 = frame_from_z_and_y(c2, -z1, t);
    area_in_frame(ctx, hood1, f1.rotation.col(0), f1.rotation.col(1), area1);
    area_in_frame(ctx, hood2, f2.rotation.col(0), f2.rotation.col(1), area2);
    if (area1.size() < ctx.min_points || area2.size() < ctx.min_points) continue;
    // Orientation 0: tip1 at c1, tip2 at c2; orientation 1 (the finger swap): tip1 at c2, tip2 at c1.
    // With the same tip on both fingers the swap is the same gripper turned half a turn about t.
    for (int o = 0; o < (same_tip ? 1 : 2); ++o) {
      ++out.evaluated;
      const bool swapped = o == 1;
      // Each tip sits at its pad offset on its area (PlanOptions::placement: touching, then
      // pressed); the pads must open to |c1 − c2| − δ(c1) − δ(c2) within Ω1 … Ω2 (eq. 11).
      const double offset_c1 = plan_detail::pad_offset(swapped ? *ctx.tip2 : *ctx.tip1, area1, ctx.options->placement,
                                                       ctx.options->pad_press_mm);
      const double offset_c2 = plan_detail::pad_offset(swapped ? *ctx.tip1 : *ctx.tip2, area2, ctx.options->placement,
                                                       ctx.options->pad_press_mm);
      const double opening = width - offset_c1 - offset_c2;
      out.min_opening = std::min(out.min_opening, opening);
      out.max_opening = std::max(out.max_opening, opening);
      if (!(ctx.omega1 <= opening && opening <= ctx.omega2)) {
        ++out.outside;
        continue;
      }
      // Cheap, exact rejection first: a cloud point inside a tip body. While the centre has no
      // collision-free grasp yet, colliding grasps are kept by how deep they reach into a body
      // (the next level narrows around the shallowest), without their γ.
      const double depth1 = body_depth(hood1, f1, swapped ? ctx.body2 : ctx.body1, offset_c1, !have_free);
      const double depth2 = body_depth(hood2, f2, swapped ? ctx.body1 : ctx.body2, offset_c2, !have_free);
      const double offset1 = swapped ? offset_c2 : offset_c1;  // tip1's
      const double offset2 = swapped ? offset_c1 : offset_c2;  // tip2's
      const bool body_collides = depth1 >= 0 || depth2 >= 0;
      if (body_collides && have_free) {
        ++out.collided;
        continue;
      }
      double cost = inf;
      if (!body_collides) {
        const std::vector<Eigen::Vector3d>& first = swapped ? area2 : area1;
        const std::vector<Eigen::Vector3d>& second = swapped ? area1 : area2;
        const plan_detail::BoundedGamma ga = plan_detail::gamma_bounded(*ctx.tip1, first, bound, offset1);
        if (ga.exact) {
          const plan_detail::BoundedGamma gb = plan_detail::gamma_bounded(*ctx.tip2, second, bound - ga.value, offset2);
          if (gb.exact) cost = ga.value + gb.value;
        }
        if (cost == inf) {
          ++out.pruned;
          continue;
        }
      }
      Candidate c;
      c.swapped = swapped;
      c.cost = cost;
      c.level = level;
      c.centre = task.centre;
      c.task = task_index;
      c.theta_index = 2 * static_cast<int>(k) + o;
      c.alpha = task.alpha;
      c.beta = task.beta;
      c.theta = task.thetas[k];
      c.grasp.c1 = swapped ? c2 : c1;
      c.grasp.c2 = swapped ? c1 : c2;
      c.grasp.n1 = swapped ? n2 : n1;
      c.grasp.n2 = swapped ? n1 : n2;
      c.grasp.t = t;
      c.grasp.label = "planned";
      c.grasp.automatic = true;
      c.offset1 = offset1;
      c.offset2 = offset2;
      c.checked = true;
      if (body_collides) {
        c.collision.checked = true;
        c.collision.collides = true;
        const bool at_c1 = depth1 >= depth2;          // the body hit deeper sits at the line's c1 …
        const int finger = at_c1 != swapped ? 1 : 2;  // … which is finger 1 unless swapped
        c.collision.piece =
            "finger " + std::to_string(finger) + ": tip " + (finger == 1 ? ctx.tip1->name : ctx.tip2->name) + " body";
        c.collision.depth_mm = std::max(depth1, depth2);
        c.severity = c.collision.depth_mm;
      } else {
        // Only grasps that could enter the ranking get the full (costlier) collision check.
        const Clock::time_point t0 = Clock::now();
        c.collision = check_collision(ctx, c.grasp, c.offset1, c.offset2, false);
        out.collision_seconds += seconds_since(t0);
        if (c.collision.checked) ++out.checks;
      }
      if (c.collision.collides) {
        ++out.collided;
        if (!body_collides) c.severity = severity_other + c.cost;
        if (!have_free && (!out.best_colliding || less_severe(c, *out.best_colliding))) out.best_colliding = c;
        continue;
      }
      out.candidates.push_back(c);
    }
  }
  return out;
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
  if (o.centres < 1 || o.centres > 1000) fail("centres expected in 1 … 1000, got " + std::to_string(o.centres));
  if (o.restarts < 0 || o.restarts > 100) fail("restarts expected in 0 … 100, got " + std::to_string(o.restarts));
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

Context make_context(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2, const GripperSetup* gripper,
                     const PlanOptions& options) {
  validate(options, tip1, tip2);
  Context ctx;
  ctx.object = &object.impl();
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
  const auto [lo1, hi1] = options.placement == PadPlacement::contact_point ? std::pair<double, double>{0.0, 0.0}
                                                                           : plan_detail::pad_offset_bounds(tip1);
  const auto [lo2, hi2] = options.placement == PadPlacement::contact_point ? std::pair<double, double>{0.0, 0.0}
                                                                           : plan_detail::pad_offset_bounds(tip2);
  ctx.line_min = ctx.omega1 + lo1 + lo2;
  ctx.line_max = ctx.omega2 + hi1 + hi2;
  if (!(std::isfinite(ctx.omega1) && std::isfinite(ctx.omega2) && ctx.omega1 >= 0 && ctx.omega2 >= ctx.omega1)) {
    throw InvalidInput("plan: expected an opening range 0 ≤ Ω1 ≤ Ω2, got " + num(ctx.omega1) + " … " + num(ctx.omega2) +
                       " mm");
  }
  return ctx;
}

/// Per-finger metrics of a grasp (tip at contact c with frame f).
PlannedFinger finger_metrics(const Context& ctx, const PlanTip& tip, int finger, const Grasp& grasp) {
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
  const double offset = plan_detail::pad_offset(tip, area.points, ctx.options->placement, ctx.options->pad_press_mm);
  out.pad_offset_mm = offset;
  if (!area.points.empty()) {
    out.gamma_mm2 = plan_detail::gamma(tip, area.points, offset);
    double sum = 0;
    double worst = 0;
    for (const Eigen::Vector3d& p : area.points) {
      const double r = p.z() - offset - tip.height_at(p.x(), p.y());
      sum += r * r;
      worst = std::max(worst, std::abs(r));
    }
    const auto n = static_cast<double>(area.points.size());
    out.residual_rms_mm = std::sqrt(sum / n);
    double mean = 0;
    for (const Eigen::Vector3d& p : area.points) mean += p.z() - tip.height_at(p.x(), p.y());
    mean /= n;
    double spread = 0;
    for (const Eigen::Vector3d& p : area.points) {
      const double r = p.z() - tip.height_at(p.x(), p.y()) - mean;
      spread += r * r;
    }
    out.shape_rms_mm = std::sqrt(spread / n);
    out.residual_max_mm = worst;
  }
  // Penetration: object points in the footprint between the body's front face and S (both moved by δ).
  const double hx = 0.5 * tip.pad.width_mm;
  const double hy = 0.5 * tip.pad.length_mm;
  const double front = tip.body_front_z_mm + offset;
  const double reach = std::max(std::abs(front), std::abs(tip.max_height() + offset));
  double penetration = 0;
  ctx.object->grid.for_each_within(out.contact, std::sqrt(hx * hx + hy * hy + reach * reach),
                                   [&](const Eigen::Vector3d& p, const Eigen::Vector3d&) {
                                     const Eigen::Vector3d q = out.frame.apply_inverse(p);
                                     if (std::abs(q.x()) > hx || std::abs(q.y()) > hy || q.z() < front) return;
                                     penetration = std::max(penetration, tip.height_at(q.x(), q.y()) + offset - q.z());
                                   });
  out.penetration_mm = penetration;
  // Contact fraction: pad grid nodes within δ of the surface.
  const double g = ctx.options->contact_grid_mm;
  const int nx = std::max(2, static_cast<int>(std::ceil(tip.pad.width_mm / g - 1e-9)) + 1);
  const int ny = std::max(2, static_cast<int>(std::ceil(tip.pad.length_mm / g - 1e-9)) + 1);
  std::size_t near = 0;
  for (int j = 0; j < ny; ++j) {
    const double y = -hy + tip.pad.length_mm * j / (ny - 1);
    for (int i = 0; i < nx; ++i) {
      const double x = -hx + tip.pad.width_mm * i / (nx - 1);
      const Eigen::Vector3d q = out.frame.apply(Eigen::Vector3d(x, y, tip.height_at(x, y) + offset));
      if (ctx.object->tree->closest_point(q).distance <= ctx.options->contact_tolerance_mm) ++near;
    }
  }
  out.contact_fraction = static_cast<double>(near) / static_cast<double>(nx * ny);
  return out;
}

GraspPlan evaluate(const Context& ctx, const Grasp& grasp) {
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
  plan.cost_mm2 = plan.fingers[0].gamma_mm2 + plan.fingers[1].gamma_mm2;
  if (ctx.gripper != nullptr) {
    const auto [pose, travel] =
        gripper_placement(*ctx.gripper, *ctx.tip1, *ctx.tip2, ctx.range, grasp, offset1, offset2);
    plan.gripper_pose = pose;
    plan.finger_travel_mm = travel;
  }
  const Clock::time_point start = Clock::now();
  plan.collision = check_collision(ctx, grasp, offset1, offset2, true);
  plan.collision_seconds = seconds_since(start);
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

}  // namespace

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
      pieces.push_back(placed_box(prefix + "tip " + tip.name + " body", t, tip.body_box_tip.center(),
                                  0.5 * tip.body_box_tip.sizes()));
    }
    for (const GripperBox& box : fingers.boxes) {
      pieces.push_back(placed_box(prefix + box.name, t, box.centre_mm, 0.5 * box.size_mm));
    }
  }
  for (const GripperBox& box : gripper.model.base_boxes) {
    pieces.push_back(placed_box("base: " + box.name, gripper_pose, box.centre_mm, 0.5 * box.size_mm));
  }
  return pieces;
}

GraspPlan evaluate_grasp(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2, const Grasp& grasp,
                         const GripperSetup* gripper, const PlanOptions& options) {
  (void)fingertip_frame(grasp, 1);  // validates the grasp
  const Context ctx = make_context(object, tip1, tip2, gripper, options);
  return evaluate(ctx, grasp);
}

GraspPlan plan_grasp(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2, const GripperSetup* gripper,
                     const PlanOptions& options) {
  const Clock::time_point start = Clock::now();
  const Context ctx = make_context(object, tip1, tip2, gripper, options);
  const unsigned threads = thread_count(options.threads);
  const auto keep = static_cast<std::size_t>(options.ranked_candidates);

  // Grasp centres: the centroid, then seeded points in a ball around it; a restart adds as many
  // fresh points from the same generator.
  std::mt19937_64 rng(options.seed);
  const double radius = options.centre_spread * (ctx.object->box.max() - ctx.object->box.min()).norm();
  std::vector<Eigen::Vector3d> centres;
  std::vector<std::vector<Candidate>> ranked;
  std::vector<std::array<double, 3>> star;  // α*, β*, θ* per centre
  std::vector<std::optional<Candidate>> centre_colliding;
  std::optional<Candidate> best_colliding;
  double collision_seconds = 0;
  std::size_t checks = 0;
  std::size_t rejections = 0;

  GraspPlan plan;
  plan.min_width_mm = inf;
  plan.max_width_mm = 0;
  std::size_t reachable_lines = 0;
  std::size_t hit_lines = 0;
  std::size_t outside = 0;  // candidates whose pad opening missed the range
  double min_opening = inf;
  double max_opening = -inf;
  const auto any_free = [&ranked] {
    return std::any_of(ranked.begin(), ranked.end(), [](const std::vector<Candidate>& l) { return !l.empty(); });
  };
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    // Restart only when nothing collision-free was found and the opening range does not rule the
    // object out altogether.
    if (attempt > 0 &&
        (any_free() || (hit_lines > 0 && (plan.min_width_mm > ctx.line_max || plan.max_width_mm < ctx.line_min)))) {
      break;
    }
    const std::size_t begin = centres.size();
    if (attempt == 0) centres.push_back(ctx.object->centroid);
    while (centres.size() < begin + static_cast<std::size_t>(options.centres)) {
      const Eigen::Vector3d u(2 * unit_random(rng) - 1, 2 * unit_random(rng) - 1, 2 * unit_random(rng) - 1);
      if (u.squaredNorm() > 1.0) continue;
      centres.push_back(ctx.object->centroid + radius * u);
    }
    const std::size_t centre_count = centres.size();
    ranked.resize(centre_count);
    star.resize(centre_count, {0.0, 0.0, 0.0});
    centre_colliding.resize(centre_count);
    for (int level = 1; level <= options.levels; ++level) {
      SearchLevel info;
      info.level = level;
      info.attempt = attempt;
      info.alpha_half_range_rad = pi / (2 * std::pow(options.kappa, level - 1));
      info.theta_half_range_rad = pi / std::pow(options.kappa, level - 1);
      info.best_cost_mm2 = inf;
      std::vector<LineTask> tasks;
      for (std::size_t c = begin; c < centre_count; ++c) {
        const auto& [a_star, b_star, t_star] = star[c];
        const std::vector<double> alphas =
            linspace(a_star - info.alpha_half_range_rad, a_star + info.alpha_half_range_rad, options.iterations);
        const std::vector<double> betas =
            linspace(b_star - info.alpha_half_range_rad, b_star + info.alpha_half_range_rad, options.iterations);
        std::vector<double> thetas;
        if (level == 1) {
          for (int k = 0; k < options.iterations; ++k) thetas.push_back(-pi + 2 * pi * k / options.iterations);
        } else {
          thetas = linspace(t_star - info.theta_half_range_rad, t_star + info.theta_half_range_rad, options.iterations);
        }
        for (const double a : alphas) {
          for (const double b : betas) tasks.push_back(LineTask{static_cast<int>(c), a, b, thetas});
        }
      }
      std::vector<LineResult> results(tasks.size());
      for (std::size_t first = 0; first < tasks.size(); first += chunk_lines) {
        const std::size_t last = std::min(tasks.size(), first + chunk_lines);
        std::vector<double> bounds(centre_count, inf);
        std::vector<char> have_free(centre_count, 0);
        for (std::size_t c = begin; c < centre_count; ++c) {
          if (ranked[c].size() >= keep) bounds[c] = ranked[c][keep - 1].cost;
          have_free[c] = ranked[c].empty() ? 0 : 1;
        }
        parallel_for(last - first, threads, [&](std::size_t i) {
          const LineTask& task = tasks[first + i];
          const auto c = static_cast<std::size_t>(task.centre);
          results[first + i] = run_line(ctx, task, centres[c], bounds[c], have_free[c] != 0, level, first + i);
        });
        for (std::size_t i = first; i < last; ++i) {
          LineResult& r = results[i];
          auto& list = ranked[static_cast<std::size_t>(r.line.centre)];
          for (Candidate& cand : r.candidates) {
            info.best_cost_mm2 = std::min(info.best_cost_mm2, cand.cost);
            if (list.size() >= keep && !before(cand, list.back())) continue;
            list.insert(std::upper_bound(list.begin(), list.end(), cand, before), cand);
            if (list.size() > keep) list.pop_back();
          }
          if (r.best_colliding) {
            if (!best_colliding || less_severe(*r.best_colliding, *best_colliding)) best_colliding = r.best_colliding;
            auto& mine = centre_colliding[static_cast<std::size_t>(r.line.centre)];
            if (!mine || less_severe(*r.best_colliding, *mine)) mine = r.best_colliding;
          }
          info.candidates += r.evaluated;
          info.pruned += r.pruned;
          info.outside_range += r.outside;
          outside += r.outside;
          min_opening = std::min(min_opening, r.min_opening);
          max_opening = std::max(max_opening, r.max_opening);
          info.collision_checks += r.checks;
          info.collisions += r.collided;
          checks += r.checks;
          rejections += r.collided;
          collision_seconds += r.collision_seconds;
          if (r.line.hit) {
            ++hit_lines;
            plan.min_width_mm = std::min(plan.min_width_mm, r.line.width_mm);
            plan.max_width_mm = std::max(plan.max_width_mm, r.line.width_mm);
          }
          if (r.line.reachable) ++reachable_lines;
          info.lines.push_back(r.line);
          r.candidates.clear();
        }
      }
      plan.evaluations += info.candidates;
      plan.levels.push_back(std::move(info));
      // The next level narrows around each centre's best collision-free grasp so far; while there
      // is none, around its least colliding one (a finer angle may clear the collision).
      for (std::size_t c = begin; c < centre_count; ++c) {
        const Candidate* pick = !ranked[c].empty()    ? &ranked[c].front()
                                : centre_colliding[c] ? &*centre_colliding[c]
                                                      : nullptr;
        if (pick != nullptr) star[c] = {pick->alpha, pick->beta, pick->theta};
      }
    }
  }
  plan.search_seconds = seconds_since(start);

  // The best collision-free candidate over all centres (every ranked candidate is collision-free).
  const Candidate* chosen = nullptr;
  for (const auto& list : ranked) {
    if (!list.empty() && (chosen == nullptr || before(list.front(), *chosen))) chosen = &list.front();
  }
  const Candidate* shown = chosen != nullptr ? chosen : (best_colliding ? &*best_colliding : nullptr);
  std::string reason;
  if (shown != nullptr) {
    GraspPlan evaluated = evaluate(ctx, shown->grasp);
    evaluated.levels = std::move(plan.levels);
    evaluated.evaluations = plan.evaluations;
    evaluated.min_width_mm = plan.min_width_mm;
    evaluated.max_width_mm = plan.max_width_mm;
    evaluated.search_seconds = plan.search_seconds;
    evaluated.collision_seconds += collision_seconds;
    plan = std::move(evaluated);
    plan.swapped = shown->swapped;
    plan.alpha_rad = shown->alpha;
    plan.beta_rad = shown->beta;
    plan.theta_rad = shown->theta;
    plan.centre = shown->centre;
    plan.level = shown->level;
    plan.grasp_centre = centres[static_cast<std::size_t>(shown->centre)];
    if (chosen == nullptr) {
      plan.feasible = false;
      reason = "every reachable grasp tried collides with the gripper or the other tip (" + std::to_string(rejections) +
               " rejected from " + std::to_string(centres.size()) +
               " grasp centres; the least colliding: " + shown->collision.piece + ")";
    }
  } else {
    plan.tips = {tip1.name, tip2.name};
    plan.range = ctx.range;
    plan.feasible = false;
    const std::string range = "Ω1 … Ω2 = " + num(ctx.omega1) + " … " + num(ctx.omega2) + " mm";
    const std::string offsets = "pad offsets of these tips " + num(ctx.line_min - ctx.omega1) + " … " +
                                num(ctx.line_max - ctx.omega2) + " mm in sum";
    if (hit_lines == 0) {
      reason = "no line through the grasp centres meets the object twice (an open or flat mesh?)";
    } else if (plan.min_width_mm > ctx.line_max) {
      reason = "the object is too large for the opening range: every line searched crosses it over at least " +
               num(plan.min_width_mm) + " mm, more than Ω2 plus the largest " + offsets + " (" + range + ")";
    } else if (plan.max_width_mm < ctx.line_min) {
      reason = "the object is too small for the opening range: every line searched crosses it over at most " +
               num(plan.max_width_mm) + " mm, less than Ω1 plus the smallest " + offsets + " (" + range + ")";
    } else if (reachable_lines == 0) {
      reason = "no line searched has an antipodal contact pair (|n1 + n2| ≤ ε = " + num(options.antipodal_tolerance) +
               ") with a width in " + num(ctx.line_min) + " … " + num(ctx.line_max) + " mm (" + range + ", " + offsets +
               ")";
    } else if (outside > 0 && outside == plan.evaluations && min_opening > ctx.omega2) {
      reason =
          "the object is too large for the opening range with these pads: every candidate's pad opening "
          "|c1 − c2| − δ1 − δ2 is at least " +
          num(min_opening) + " mm, more than Ω2 (" + range + ")";
    } else if (outside > 0 && outside == plan.evaluations && max_opening < ctx.omega1) {
      reason =
          "the object is too small for the opening range with these pads: every candidate's pad opening "
          "|c1 − c2| − δ1 − δ2 is at most " +
          num(max_opening) + " mm, less than Ω1 (" + range + ")";
    } else if (outside > 0 && outside == plan.evaluations) {
      reason = "no candidate's pad opening |c1 − c2| − δ1 − δ2 lies in " + range + " (they span " + num(min_opening) +
               " … " + num(max_opening) + " mm)";
    } else {
      reason = "no reachable line has contact areas of at least " + std::to_string(ctx.min_points) +
               " points on both fingers";
    }
  }
  if (!reason.empty()) plan.reason = reason;
  plan.centres = centres;
  plan.collision_checks = checks;
  plan.collision_rejections = rejections;
  plan.total_seconds = seconds_since(start);
  return plan;
}

}  // namespace tipforge
