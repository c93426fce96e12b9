#pragma once
/// \file
/// Quasi-static pull test of a parallel-gripper grasp (paper §VI-B.2, Figs. 12–14; model in
/// docs/stability.md): the largest force through the object's centre of mass that the two placed
/// pads resist along ± X^F, ± Y^F, ± Z^F of finger 1's frame, each a linear program solved with
/// GLPK's simplex, and the same over seeded perturbed executions of the grasp (Fig. 14).
///
/// Model. A pad point is in contact where its signed distance to the object is ≤ the compliance
/// depth c; its force lies in a Coulomb cone (friction μ) around the object's outward normal at
/// the nearest surface point, linearised by `cone_edges` edges. Each finger is rigid except along
/// its opening direction o_j, where the motor holds it: the load L_j = −Σ_{k ∈ j} f_k · o_j ≥ 0 and
/// L_1 + L_2 = 2F (F the grip force per finger). The pull s·d acts through the centre of mass with
/// no torque; force and moment balance about it; maximise s ≥ 0. Unbounded (caged along d):
/// reported and capped; infeasible (the squeeze alone pushes the object out): 0.

#include "tipforge/core/mesh.hpp"
#include "tipforge/core/rigid_transform.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tipforge {

/// Parameters of the pull test (the `model` block of plan.json's `stability`).
struct StabilityOptions {
  double friction = 0.5;     ///< μ, Coulomb friction between pad and object, ≥ 0
  double grip_force_n = 20;  ///< F, grip force per finger, N, > 0 (gripper model's grip_force_n; Baxter 20 N)
  double compliance_mm =
      1.0;  ///< c: pad points with signed distance ≤ c touch (the soft pad closes such gaps), mm, ≥ 0
  double pull_cap_n = 30;  ///< pulls are reported at most this (the paper's dynamometer limit), N, > 0
  int cone_edges = 8;      ///< edges of the linearised friction cone, ≥ 8 and a multiple of 4
  unsigned threads = 0;    ///< worker threads for the perturbed executions, 0 = all cores; results do not depend on it
};

/// Parameters of the perturbed executions (paper Fig. 14; the `robustness` block of plan.json).
struct RobustnessOptions {
  int samples = 32;        ///< N perturbed executions, ≥ 0 (0 turns robustness off)
  double sigma_mm = 1.0;   ///< σ_t: standard deviation of the gripper's position error per axis, mm, ≥ 0
  double sigma_deg = 3.0;  ///< σ_r: standard deviation of the rotation error per axis (rotation vector), degrees, ≥ 0
  double threshold_n = 5.0;  ///< a perturbed grasp holds when its stability (min_n) is ≥ this, N
  std::uint64_t seed = 1;    ///< seed of the perturbations (sample i uses its own stream derived from seed and i)
};

/// One placed pad: the finger's contact surface as the planner places it (pad offset included).
struct PlacedPad {
  /// Pad frame F → object (mm): the planner's fingertip frame (Z^F toward the object, Y^F the finger).
  RigidTransform frame;
  std::vector<Eigen::Vector3d> points;  ///< pad surface points in F, mm (τ nodes at S + δ)
  std::vector<Eigen::Vector3d>
      normals;  ///< unit pad surface normals in F toward the object, one per point; empty = Z^F
  /// Unit direction (object frame) in which this finger moves when the gripper opens: −Z^F for a
  /// pad facing the other finger along the grasp axis.
  Eigen::Vector3d opening = -Eigen::Vector3d::UnitZ();
};

/// A pad from a height field over a regular grid in F (the planner's τ grid): node (i, j) at
/// x_i = −w/2 + i·w/(count_x − 1), y_j likewise, z = heights[j·count_x + i] + offset_mm; normals
/// (−∂S/∂x, −∂S/∂y, 1) normalised, by central differences (one-sided on the border). The opening
/// direction is −Z^F of `frame`.
/// \throws InvalidInput for count_x or count_y < 2, a heights size other than count_x·count_y, a
///         non-positive size or a non-finite value
[[nodiscard]] PlacedPad placed_pad_from_grid(const RigidTransform& frame, int count_x, int count_y, double width_mm,
                                             double length_mm, const std::vector<double>& heights,
                                             double offset_mm = 0);

/// A grasp as the pull test sees it.
struct StabilityGrasp {
  std::array<PlacedPad, 2> pads;  ///< finger 1, finger 2; pull directions are finger 1's frame axes
  /// Gripper frame G → object (mm): perturbations of an execution move and turn it about its origin.
  RigidTransform gripper_pose;
};

/// An object prepared for pull tests: the mesh (mm), a closest-point tree, welded adjacency for
/// signed distances and contact normals at edges and vertices, and the centre of mass. Queries are
/// const and thread-safe.
class StabilityObject {
 public:
  /// \param mesh the object, mm; outward-oriented
  /// \throws InvalidInput when the mesh has no face of positive area or a non-finite vertex
  explicit StabilityObject(const TriangleMesh& mesh);
  ~StabilityObject();
  StabilityObject(StabilityObject&& other) noexcept;
  StabilityObject& operator=(StabilityObject&& other) noexcept;
  StabilityObject(const StabilityObject&) = delete;
  StabilityObject& operator=(const StabilityObject&) = delete;

  /// Centre of mass, mm: the volume centroid of a closed mesh (uniform density), the area centroid
  /// of an open one (see warning()).
  [[nodiscard]] Eigen::Vector3d centre_of_mass() const;
  [[nodiscard]] bool closed() const;  ///< no boundary or non-manifold edge after welding equal positions
  /// Empty for a closed mesh; otherwise one sentence saying the area centroid stands in for the
  /// centre of mass.
  [[nodiscard]] const std::string& warning() const;
  /// Half the bounding-box diagonal, mm (the lever-arm scale of the moment rows).
  [[nodiscard]] double size_mm() const;

  /// Signed distance of `point` (object frame, mm) to the surface (negative inside) and the contact
  /// normal there: the outward normal of the nearest face; on an edge or vertex, the normal in that
  /// feature's normal cone closest to −pad_normal (the pad's surface decides, as a soft pad wraps
  /// an edge). Signs at edges and vertices use angle-weighted pseudo-normals.
  struct Query {
    double signed_distance_mm = 0;                      ///< < 0 inside
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit outward contact normal
    std::size_t face = 0;                               ///< the nearest face (a hint for a nearby query)
  };
  /// No hint: the closest-point search starts from nothing.
  static constexpr std::size_t no_hint = static_cast<std::size_t>(-1);
  /// \param pad_normal unit pad normal toward the object (object frame)
  /// \param hint_face a face near the answer (e.g. Query::face of a nearby point): the same result,
  ///        found faster (where faces are equally near, which one decides may differ)
  [[nodiscard]] Query query(const Eigen::Vector3d& point, const Eigen::Vector3d& pad_normal,
                            std::size_t hint_face = no_hint) const;
  /// Signed distance only (faster: no normal-cone search), mm; `hint_face` as for query(), and the
  /// nearest face into `face` when it is not null.
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& point, std::size_t hint_face = no_hint,
                                       std::size_t* face = nullptr) const;

  struct Impl;
  /// The module's private state (stability_internal.hpp's helpers work on it).
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Pull directions in finger 1's frame, in the order of StabilityResult's arrays.
enum class PullDirection { plus_x = 0, minus_x, plus_y, minus_y, plus_z, minus_z };
/// "+x", "-x", "+y", "-y", "+z", "-z".
[[nodiscard]] const char* pull_direction_name(PullDirection direction);

/// The pull test of one grasp.
struct StabilityResult {
  StabilityOptions model;            ///< the options used
  std::array<double, 6> pull_n{};    ///< largest resisted pull per direction, capped at pull_cap_n, N
  std::array<bool, 6> unbounded{};   ///< the LP was unbounded (caged along the direction); pull_n is the cap
  std::array<bool, 6> infeasible{};  ///< no equilibrium even without a pull (the squeeze ejects the object); pull_n = 0
  double min_n = 0;                  ///< stability: min over ± X^F, ± Z^F (the paper's four), N
  double min_all_n = 0;              ///< min over all six, N
  std::array<std::size_t, 2> contacts{};  ///< pad points in contact per finger
  std::size_t lp_columns = 0;             ///< cone columns of the LP (contacts × cone edges)
  std::size_t lp_generated = 0;           ///< of those, the column generation needed (docs/stability.md)
  int lp_iterations = 0;                  ///< simplex iterations over the six LPs
};

/// The pull test of `grasp` on `object`.
/// \throws InvalidInput for options out of range (naming the option), a pad with mismatched
///         normals or a non-unit opening direction
/// \throws SolverError when GLPK fails (not for an unbounded or infeasible LP)
[[nodiscard]] StabilityResult grasp_stability(const StabilityObject& object, const StabilityGrasp& grasp,
                                              const StabilityOptions& options = {});

/// The perturbed executions of one grasp (paper Fig. 14).
struct RobustnessResult {
  int samples = 0;            ///< N
  double sigma_mm = 0;        ///< σ_t, mm
  double sigma_deg = 0;       ///< σ_r, degrees
  double threshold_n = 0;     ///< hold threshold, N
  double hold_fraction = 0;   ///< fraction of samples whose min_n ≥ threshold
  double mean_min_n = 0;      ///< mean of min_n over the samples, N
  double p10_min_n = 0;       ///< 10th percentile of min_n (linear interpolation at rank 0.1·(N − 1)), N
  std::vector<double> min_n;  ///< min_n of each sample, in sample order, N
};

/// N perturbed executions: sample i turns the gripper about its origin by a rotation vector with
/// N(0, σ_r²) components and moves it by N(0, σ_t²) per axis (frame G); each finger then closes
/// along its closing direction −o_j until its pad's smallest signed distance equals the planned
/// one (the same press as planned); contacts and the pull test are recomputed. Samples run in
/// parallel; results do not depend on the thread count.
/// \throws InvalidInput / SolverError as grasp_stability, or for robustness options out of range
[[nodiscard]] RobustnessResult grasp_robustness(const StabilityObject& object, const StabilityGrasp& grasp,
                                                const StabilityOptions& options = {},
                                                const RobustnessOptions& robustness = {});

/// Checks options as grasp_stability does. \throws InvalidInput naming the option
void validate_stability_options(const StabilityOptions& options);
/// Checks robustness options. \throws InvalidInput naming the option
void validate_robustness_options(const RobustnessOptions& options);

}  // namespace tipforge
