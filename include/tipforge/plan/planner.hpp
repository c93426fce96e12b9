#pragma once
/// \file
/// Hierarchical grasp planning for a parallel gripper with a pair of fingertips (paper §V,
/// Algorithm 2, eq. 11–12), with the collision check and the contact metrics of the verification
/// mode (docs/verification.md).
///
/// Search (Algorithm 2). Grasp centres g_c are the object cloud's centroid and `centre_count − 1` seeded
/// points in a ball around it. For each centre and level l = 1 … L the directions
/// d(α, β) = (cos β cos α, cos β sin α, sin β) sweep α, β over linspace(α* ± π/(2κ^(l−1)), iter)
/// (level 1: [−π/2, π/2]); the line g_c + s·d meets the mesh (CGAL AABB tree, built once per
/// object) and its two extreme intersections are c1 (smallest s) and c2 with contact normals n1, n2.
/// Lines failing eq. 11 (|n1 + n2| ≤ ε, and Ω1 ≤ |c1 − c2| − δ1 − δ2 ≤ Ω2 for some pad offsets δ
/// the tips allow, see below) are skipped. The finger direction
/// t(θ) = cos θ·e_β + sin θ·e_α (e_α, e_β the spherical unit vectors, orthogonal to d) sweeps
/// θ ∈ linspace(θ* ± π/κ^(l−1), iter) (level 1: iter values over the full turn, the duplicate end
/// of [−π, π] dropped). Each (c1, c2, t) gives the contact areas C1, C2 of eq. 1–2 in the two
/// fingertip frames, and the cost of eq. 12 with the finger swap,
/// min(γ(τ1, C1) + γ(τ2, C2), γ(τ1, C2) + γ(τ2, C1)).
///
/// Pad offset. The contact c_i is where the line meets the object, but a tip's surface S need not
/// pass through F's origin there (a cradle's floor lies above it and its rims higher still, so with
/// S = 0 at c_i the pad would sit millimetres inside a smooth object). Each tip is therefore placed
/// along Z^F on its area (PadPlacement): advanced until it touches, then pressed in by at most
/// pad_press_mm, never beyond its least-squares fit; the pad surface is S + δ_i in the contact
/// frame. γ, the residuals, the penetration and the contact fraction use S + δ_i; the pads'
/// references sit at c1 + δ1·Z^F1 and c2 + δ2·Z^F2, so the gripper opens to |c1 − c2| − δ1 − δ2,
/// which must lie in Ω1 … Ω2 (eq. 11), and the gripper pose, the travel and the collision check
/// (tip bodies included) use those references.
///
/// Each level narrows the ranges around the best collision-free grasp of that centre so far
/// (α*, β*, θ*), as Algorithm 2 keeps cost* across levels.
///
/// Collisions: a candidate whose cost could enter its centre's ranking is checked (gripper boxes,
/// tip bodies and the two pads, see CollisionReport) and dropped when it collides, so the ranking
/// holds only collision-free grasps and the next level narrows around the best of them; both finger
/// assignments (the swap) are kept as separate candidates, since only one of them may collide.
///
/// Determinism: the lines of a level are evaluated in parallel in fixed chunks; candidates whose
/// cost provably exceeds the K-th best collision-free cost of their centre (K = ranked_candidates,
/// known before the chunk) stop early; everything else is exact and merged in a fixed order, so
/// results do not depend on the thread count.

#include "tipforge/contact/grasp.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/mesh.hpp"
#include "tipforge/core/point_cloud.hpp"
#include "tipforge/core/rigid_transform.hpp"
#include "tipforge/plan/collision.hpp"
#include "tipforge/plan/gripper.hpp"
#include "tipforge/plan/plan_tip.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// Options of PlanObject: how the object cloud P is sampled.
struct PlanObjectOptions {
  double sampling_mm = 1.5;  ///< spacing of the sampled cloud P (sample_surface), mm
  std::uint64_t seed = 1;    ///< sampling seed
  unsigned threads = 0;      ///< sampling threads, 0 = all cores (the cloud does not depend on it)
};

/// An object prepared once for planning: the mesh (mm), its AABB tree, the sampled cloud P with
/// normals and a grid over it, and the collision mesh. Shared by every tip pair planned on it.
class PlanObject {
 public:
  /// \param mesh the object, mm (load_mesh with its unit)
  /// \param name label for reports (e.g. the file stem)
  /// \throws InvalidInput when the mesh has no face of positive area or bad coordinates
  PlanObject(TriangleMesh mesh, std::string name = "object", const PlanObjectOptions& options = {});
  ~PlanObject();
  PlanObject(PlanObject&& other) noexcept;
  PlanObject& operator=(PlanObject&& other) noexcept;
  PlanObject(const PlanObject&) = delete;
  PlanObject& operator=(const PlanObject&) = delete;

  [[nodiscard]] const std::string& name() const;     ///< label
  [[nodiscard]] const TriangleMesh& mesh() const;    ///< the mesh, mm
  [[nodiscard]] const PointCloud& cloud() const;     ///< the sampled cloud P, mm, with unit outward normals
  [[nodiscard]] Eigen::Vector3d centroid() const;    ///< mean of P, mm
  [[nodiscard]] bool closed() const;                 ///< the mesh is closed (no boundary or non-manifold edge)
  [[nodiscard]] double sampling_mm() const;          ///< spacing of P
  [[nodiscard]] double preparation_seconds() const;  ///< wall time spent preparing

 private:
  friend struct PlanObjectAccess;  // the planner's view of the search structures (src/plan)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A gripper model with the chosen configuration.
struct GripperSetup {
  GripperModel model;                  ///< templates/grippers/<name>.yaml
  GripperConfiguration configuration;  ///< slot and finger type
};

/// How a tip is placed along Z^F on its contact area (the pad offset δ, see the file comment).
enum class PadPlacement {
  /// δ = min(min_p r_p + press, mean_p r_p), r_p = p_z − S(x_p, y_p): the pad advanced along Z^F
  /// until it touches the area, then pressed in by at most PlanOptions::pad_press_mm, never beyond
  /// its least-squares fit (the mean), and never more than h/2 from the contact (so c_i stays in
  /// the cuboid of its area; a deeper point under a rim then shows as penetration). press = 0: a
  /// rigid pad touching; press = ∞: least squares.
  pressed,
  contact_point,  ///< δ = 0: S = 0 at the contact point, as in the paper
};

/// The spellings of PadPlacement in plan.json's options (from_string / enum_name).
constexpr std::array<EnumName<PadPlacement>, 2> enum_names(PadPlacement) {
  return {{{PadPlacement::pressed, "pressed"}, {PadPlacement::contact_point, "contact_point"}}};
}

/// Options of plan_grasp(). Defaults: the paper's L = 3, iter = 10 and κ = 4 (the paper asks κ ∈ N;
/// with iter = 10, level 1 samples every 20°, so level 2 must span at least ±10°: π/(2κ) ≥ π/18
/// means κ ≤ 9; κ = 4 gives ±22.5° / 5° steps at level 2 and ±5.6° / 1.25° at level 3).
/// Most grasps one search may sample, (restarts + 1) × levels × centre_count × iterations³ (the
/// default samples 27,000): PlanOptions beyond it are refused before any work (docs/cli.md).
inline constexpr double max_search_samples = 2.5e5;

struct PlanOptions {
  int levels = 3;       ///< L, ≥ 1
  int iterations = 10;  ///< iter, samples per range and level, ≥ 2
  double kappa = 4;     ///< κ, range reduction per level, ≥ 1
  /// ε of eq. 11, |n1 + n2| ≤ ε (0.35 ≈ the normals 20° from antipodal).
  double antipodal_tolerance = 0.35;
  int centre_count = 3;  ///< number of grasp centres g_c, ≥ 1 (the first is the centroid)
  /// When no collision-free grasp was found (and the opening range does not rule the object out),
  /// the hierarchy runs again from `centre_count` fresh seeded centres, at most this many times, ≥ 0.
  int restarts = 2;
  double centre_spread = 0.15;  ///< radius of the ball of centres, fraction of the object's bounding-box diagonal
  /// Ω1, Ω2 of eq. 11 (mm). When unset they come from the gripper (opening_range()); without a
  /// gripper both must be set.
  std::optional<double> min_opening_mm;
  std::optional<double> max_opening_mm;  ///< Ω2, see min_opening_mm
  /// Contact normal n_i: mean outward normal of the cloud points within this radius of c_i that
  /// face finger i (the hit face's normal when there are none), mm. A pad touches a patch, not a
  /// point: at an edge the normal is the bisector, so edges can pass eq. 11's antipodal test.
  double normal_radius_mm = 3.0;
  /// A contact area needs at least this fraction of the points a flat contact filling the pad
  /// would have (w·l / sampling²): slivers at a rim are not contacts.
  double min_area_fraction = 0.1;
  /// K: collision-free candidates ranked per centre, ≥ 1. A candidate is checked for collisions only
  /// when its cost could enter its centre's K best; the K-th best bounds the early stop of γ.
  int ranked_candidates = 1;
  PadPlacement placement = PadPlacement::pressed;  ///< how δ_i is chosen
  double pad_press_mm = 0.5;          ///< how far a pad may press in past touching (PadPlacement::pressed), mm, ≥ 0
  double contact_tolerance_mm = 0.5;  ///< δ of the contact fraction
  double contact_grid_mm = 0.5;       ///< pad grid spacing of the contact fraction
  bool check_collisions = true;       ///< with a gripper: reject grasps whose gripper or tips collide
  std::uint64_t seed = 1;             ///< seeds the grasp centres
  unsigned threads = 0;               ///< worker threads, 0 = all cores; results do not depend on it
};

/// One finger of a planned grasp: where it touches and how well the tip matches there.
struct PlannedFinger {
  int finger = 1;                                     ///< 1 or 2 (finger 1 at c1: Rethink's right finger, on −y of G)
  std::string tip;                                    ///< tip name
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  ///< c_i, object frame, mm
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   ///< n_i (averaged contact normal), unit
  /// Contact frame F_i → object at c_i (eq. 1–2: the cuboid of the contact area), mm. The tip's
  /// own fingertip frame is this frame moved by pad_offset_mm along its Z.
  RigidTransform frame;
  /// δ_i: the tip's offset along Z^F on its area (PlanOptions::placement); the pad surface is
  /// S + δ_i in `frame`, mm (> 0: the pad reaches past c_i into the object, < 0: it stays behind).
  double pad_offset_mm = 0;
  std::size_t area_points = 0;  ///< |C_i|
  /// Of them, the points over the tip's support (PlanTip::support; all of them for a tip without
  /// one): the residuals are taken over these (over all |C_i| when there are none).
  std::size_t supported_area_points = 0;
  double gamma_mm2 = 0;  ///< γ(τ(tip), C_i), mm²
  /// RMS of r_p = p_z − δ_i − S(x_p, y_p) over the supported points of C_i (see
  /// supported_area_points), mm
  double residual_rms_mm = 0;
  double residual_max_mm = 0;  ///< max |r_p| over the same points, mm
  /// RMS of r_p − mean(r) over the same points: the residual with the pad at its least-squares offset, the fit's
  /// own measure (design.json's rms_mm), whatever the placement, mm.
  double shape_rms_mm = 0;
  double contact_fraction = 0;  ///< pad grid nodes within δ of the object surface / all nodes
  /// Of the pad grid nodes within δ of the object surface, the share on the tip's support
  /// (PlanTip::support): contacts where the tip was designed; 1 for a tip without a support, 0 when
  /// no node touches.
  double designed_contact_fraction = 0;
  /// Largest penetration of the pad into the object: max over cloud points in the pad footprint,
  /// between the body's front face and S (both moved by δ_i), of S(x, y) + δ_i − z; 0 when none
  /// (what the soft pad absorbs), mm.
  double penetration_mm = 0;
};

/// One line of the search (a point of the paper's Fig. 5).
struct SearchedLine {
  int centre_index = 0;                          ///< index of its grasp centre in PlanDiagnostics::grasp_centres
  double alpha_rad = 0;                          ///< α
  double beta_rad = 0;                           ///< β
  bool hit = false;                              ///< the line met the mesh twice or more
  bool reachable = false;                        ///< eq. 11 held
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero();  ///< first intersection (when hit), mm
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero();  ///< last intersection (when hit), mm
  double width_mm = 0;                           ///< |c1 − c2| (when hit)
  double antipodal = 0;                          ///< |n1 + n2| (when hit)
};

/// One level of the hierarchy over all centres.
struct SearchLevel {
  int level = 1;                     ///< l, 1 … L
  int attempt = 0;                   ///< 0, or the restart that ran this level (PlanOptions::restarts)
  double alpha_half_range_rad = 0;   ///< π/(2κ^(l−1))
  double theta_half_range_rad = 0;   ///< π/κ^(l−1)
  std::vector<SearchedLine> lines;   ///< every line tried, centre-major
  std::size_t candidates = 0;        ///< (c1, c2, t) triples evaluated with both areas large enough
  std::size_t pruned = 0;            ///< of those, stopped early (provably not among the K best)
  std::size_t collision_checks = 0;  ///< grasps checked for collisions (those good enough to rank)
  std::size_t collisions = 0;        ///< of those, rejected
  std::size_t outside_range = 0;     ///< candidates whose pad opening |c1 − c2| − δ1 − δ2 missed Ω1 … Ω2
  double best_cost_mm2 = 0;          ///< best cost found at this level (+∞ when none)
};

/// The collision check of one grasp.
struct CollisionReport {
  bool checked = false;    ///< a gripper was given and checks were on
  bool collides = false;   ///< some piece meets the object, or the tips meet each other
  std::string piece;       ///< the first piece found colliding ("finger 1: knuckle", "tips", …)
  double depth_mm = 0;     ///< its MPR penetration depth (0 for containment or tip contact)
  std::size_t pieces = 0;  ///< pieces tested
};

/// Wall times of one plan_grasp call, s (they vary from run to run; nothing else does).
struct PlanTimings {
  double search_s = 0;     ///< wall time of the search
  double collision_s = 0;  ///< time spent in collision checks, summed over the worker threads
  double total_s = 0;      ///< wall time of plan_grasp
};

/// A collision-free candidate of the search (for objectives other than eq. 12's cost).
struct RankedGrasp {
  Grasp grasp;           ///< tips[0] at c1
  double cost_mm2 = 0;   ///< eq. 12
  int level = 0;         ///< level that found it
  int centre_index = 0;  ///< its grasp centre
  double alpha_rad = 0;  ///< α of its line
  double beta_rad = 0;   ///< β
  double theta_rad = 0;  ///< θ of t
  bool swapped = false;  ///< the finger swap won
};

/// How plan_grasp found its answer: the searched lines (the paper's Fig. 5), counts and timings.
/// Not part of the answer; evaluate_grasp leaves it empty but for the collision timing.
struct PlanDiagnostics {
  /// The best collision-free candidates over all centres by eq. 12, best first: at most
  /// PlanOptions::ranked_candidates (each centre keeps that many). Not written to plan.json.
  std::vector<RankedGrasp> ranked;
  std::vector<Eigen::Vector3d> grasp_centres;  ///< the grasp centres g_c searched, mm
  std::vector<SearchLevel> levels;             ///< the searched lines per level and attempt
  double min_width_mm = 0;                     ///< narrowest |c1 − c2| over the lines that hit (+∞ when none)
  double max_width_mm = 0;                     ///< widest
  std::size_t evaluations = 0;                 ///< candidates evaluated over all levels
  std::size_t collision_checks = 0;            ///< grasps checked for collisions
  std::size_t collision_rejections = 0;        ///< of those, rejected
  PlanTimings timings;                         ///< wall times
};

/// Result of plan_grasp(): the best reachable, collision-free grasp, or why there is none, and
/// (apart) how it was found.
struct GraspPlan {
  bool feasible = false;  ///< a grasp satisfying eq. 11 and the collision check was found
  std::string reason;     ///< when infeasible: one sentence (too large, too small, no antipodal pair, collisions)
  std::array<std::string, 2> tips;  ///< tip on finger 1 (the pair's first) and finger 2
  Grasp grasp;                      ///< c1, c2, n1, n2, t (tips[0] at c1); label "planned"
  double width_mm = 0;              ///< |c1 − c2|
  double pad_opening_mm = 0;        ///< |c1 − c2| − δ1 − δ2: the distance of the pads' references (eq. 11)
  double cost_mm2 = 0;              ///< eq. 12 for tips[0] at c1 and tips[1] at c2, mm²
  bool swapped = false;             ///< the finger swap won: tips[0] went to the line's far intersection
  double antipodal = 0;             ///< |n1 + n2|
  /// ε of eq. 11 the plan was searched with (PlanOptions::antipodal_tolerance).
  double antipodal_tolerance = 0;
  /// Why that ε (set by the caller, e.g. run_verification: "--epsilon", or the tips' training
  /// grasps); empty when not said.
  std::string antipodal_tolerance_source;
  double alpha_rad = 0;                                    ///< α of the line
  double beta_rad = 0;                                     ///< β
  double theta_rad = 0;                                    ///< θ of t
  int centre_index = 0;                                    ///< index of its grasp centre in diagnostics.grasp_centres
  Eigen::Vector3d grasp_centre = Eigen::Vector3d::Zero();  ///< that centre g_c, mm
  int level = 0;                                           ///< level that found it
  std::array<PlannedFinger, 2> fingers;                    ///< per finger
  OpeningRange range;  ///< Ω1 … Ω2 used (and the gripper's misalignment when known)
  /// Gripper frame G → object (mm): y_G along c1 → c2, z_G = t, origin such that the midpoint of the
  /// two pads' contact references is the midpoint of c1 + δ1·Z^F1 and c2 + δ2·Z^F2 (each pad then
  /// sits range.misalignment_mm / 2 across its contact). Identity without a gripper.
  RigidTransform gripper_pose;
  double finger_travel_mm = 0;  ///< travel of each finger for pad_opening_mm (within the gripper's limits)
  CollisionReport collision;    ///< of the returned grasp (the best one tried when none was free)
  PlanDiagnostics diagnostics;  ///< the search behind it
};

/// Plans the best grasp of `tip1` (finger 1) and `tip2` (finger 2) on `object` (Algorithm 2).
/// Expected failures (object too large or small for Ω1 … Ω2, no antipodal pair, every candidate
/// colliding) are results with feasible = false and a reason, not exceptions.
/// \param gripper may be null: no collision check, options must give Ω1 and Ω2
/// \throws InvalidInput for options out of range (naming the option), Ω1 > Ω2, no gripper and no
///         opening range, or tips whose depth differs
[[nodiscard]] GraspPlan plan_grasp(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2,
                                   const GripperSetup* gripper, const PlanOptions& options = {});

/// The metrics of one given grasp (tip1 at c1, tip2 at c2): contact areas (extract_contact_area on
/// the object cloud), the pad offsets, γ, residuals, contact fraction, penetration, normals; and,
/// with a gripper, the gripper pose and the collision check. Used by plan_grasp for its result; public for tests and
/// for checking a grasp from elsewhere. \throws InvalidInput for a degenerate grasp (c1 = c2, t parallel to the axis)
[[nodiscard]] GraspPlan evaluate_grasp(const PlanObject& object, const PlanTip& tip1, const PlanTip& tip2,
                                       const Grasp& grasp, const GripperSetup* gripper,
                                       const PlanOptions& options = {});

/// The convex collision pieces of a grasp in the object frame: for each finger its tip's body box
/// and the finger boxes of the configuration, then the base boxes. `tip1` on finger 1.
/// \throws InvalidInput as the gripper functions
[[nodiscard]] std::vector<OrientedBox> gripper_pieces(const GripperSetup& gripper, const PlanTip& tip1,
                                                      const PlanTip& tip2, const RigidTransform& gripper_pose,
                                                      double finger_travel_mm);

}  // namespace tipforge
