#pragma once
/// \file
/// The verification stage behind `tipforge plan` and `tipforge check` (docs/verification.md): for
/// every object and every tip pair, the planned grasp of the pair and of the flat-tip baseline,
/// written as OUT/plan.json and coloured PLY point clouds, with a summary table.

#include "tipforge/plan/plan_file.hpp"
#include "tipforge/plan/plan_stability.hpp"
#include "tipforge/plan/planner.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// An object to verify on.
struct VerifyObject {
  std::filesystem::path path;  ///< mesh file
  double scale_to_mm = 1.0;    ///< file units → mm (parse_length_unit)
  std::string unit = "mm";     ///< the unit as given, for the report
};

/// A pair of tips, by index into the tips given to run_verification (first on finger 1).
struct VerifyPair {
  std::size_t first = 0;   ///< tip on finger 1
  std::size_t second = 0;  ///< tip on finger 2
};

/// Options of run_verification().
struct VerifyOptions {
  PlanOptions plan;  ///< planner options (shared by every pair and the baseline)
  /// ε of eq. 11 per pair: at least plan.antipodal_tolerance (the paper's 0.35 by default) and the
  /// largest |n1 + n2| of the pair's training grasps (PlanTip::training_antipodal), so a tip
  /// designed from off-normal contacts is planned where it was trained (true); or exactly
  /// plan.antipodal_tolerance for every pair (false: `--epsilon`). plan.json says which and why.
  bool epsilon_from_training = true;
  PlanObjectOptions object;                     ///< cloud sampling of each object
  std::optional<GripperSetup> gripper;          ///< gripper model and configuration (collisions, Ω1 … Ω2)
  bool write_ply = true;                        ///< also write the PLY point clouds
  VerifyCommand command = VerifyCommand::plan;  ///< the command, recorded in plan.json
  std::string design;                           ///< design.json path (plan) or empty (check), recorded
  std::string job_hash;  ///< the job's hash as design.json records it (plan) or empty (check), recorded
  /// The files the tips came from (design.json, or the tip STLs and solids.json), with their hashes,
  /// recorded in plan.json's `inputs` before each object's and the gripper's.
  std::vector<InputRecord> inputs;
  /// The pull test of every feasible plan (docs/stability.md); unset turns it off
  /// (`--no-stability`). Its grip force is the caller's: the CLI takes the gripper model's.
  std::optional<StabilityOptions> stability = StabilityOptions{};
  RobustnessOptions robustness;  ///< perturbed executions of each plan (samples = 0: off)
  /// PlanObjective::stability (needs `stability`): the planner ranks at least this many
  /// collision-free candidates per centre (PlanOptions::ranked_candidates), the best this many by
  /// eq. 12 get the pull test, and the one with the highest min_n is planned (ties: the lower cost).
  PlanObjective objective = PlanObjective::residual;
  int objective_candidates = 16;  ///< see objective, ≥ 1
  /// Plan only the objects at positions k with k mod shard_count = shard_index (`--shard I/N`);
  /// folder names and summary rows are those of the whole batch, so shards merge into what one
  /// run gives (merge_plan_shards). shard_count = 1: every object.
  std::size_t shard_index = 0;
  std::size_t shard_count = 1;  ///< see shard_index, ≥ 1
  /// Called before each object and pair (done, total, what), e.g. for a progress bar; may be empty.
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
};

/// One pair on one object: the designed pair and the flat baseline.
struct PairVerification {
  std::array<std::string, 2> tips;  ///< names of the pair's tips
  GraspPlan designed;               ///< the pair's plan
  GraspPlan flat;                   ///< the flat-tip pair's plan (the same for every pair of an object)
  std::filesystem::path ply;        ///< PLY of the pair's grasp (empty when not written)
  PlanStability stability;          ///< the pull test of `designed` (computed = false when off or infeasible)
  PlanStability flat_stability;     ///< the pull test of `flat`
};

/// Everything verified on one object.
struct ObjectVerification {
  VerifyObject object;                  ///< the input
  std::string name;                     ///< file stem
  std::string object_hash;              ///< content hash of the mesh file (recorded in plan.json's inputs)
  std::size_t triangles = 0;            ///< faces of the mesh
  bool closed = false;                  ///< the mesh is closed
  std::size_t cloud_points = 0;         ///< points of the sampled cloud P
  Eigen::AlignedBox3d bbox_mm;          ///< bounding box of the mesh, mm
  std::vector<PairVerification> pairs;  ///< in the order given
  std::filesystem::path json;           ///< the plan.json written
  std::filesystem::path flat_ply;       ///< PLY of the flat baseline's grasp (empty when not written)
  double prepare_seconds = 0;           ///< loading and preparing the object (tree, cloud, grids)
  double total_seconds = 0;             ///< everything for this object
};

/// Result of run_verification().
struct VerificationResult {
  std::vector<ObjectVerification> objects;  ///< in the order given
  std::filesystem::path summary;            ///< OUT/summary.json for several objects (empty for one)
};

/// Plans every pair and the flat baseline on every object and writes the reports: for one object
/// OUT/plan.json, OUT/plan_<A>_<B>.ply per pair and OUT/plan_flat.ply; for several objects the same
/// in OUT/<object stem>/ (numbered when stems repeat) and OUT/summary.json. All files atomically.
/// With options.shard_count > 1 only the shard's objects are planned, always in the batch layout,
/// and summary.json records the shard.
/// An infeasible grasp is a result (feasible: false with the reason), not an error.
/// \throws InvalidInput when there is no object, no pair, a pair indexes a missing tip, the shard
///         index is not below the count, or a mesh cannot be read (the message names the file);
///         IoError when a file cannot be written
[[nodiscard]] VerificationResult run_verification(const std::vector<VerifyObject>& objects,
                                                  const std::vector<PlanTip>& tips,
                                                  const std::vector<VerifyPair>& pairs, const PlanTip& flat,
                                                  const VerifyOptions& options, const std::filesystem::path& out_dir);

/// The summary table (one row per object and pair: feasible, cost, residual RMS per finger,
/// contact fraction, penetration, stability (min_n, N) and hold fraction when computed, designed
/// vs flat), then, with the pull test, the line "designed holds more than flat on X of Y objects"
/// (an object counts when its best designed pair's min_n exceeds the flat baseline's).
[[nodiscard]] std::string format_verification_summary(const VerificationResult& result);

/// 0 when every designed pair has a feasible grasp on every object, else 4 (a verification found
/// the design wanting; docs/verification.md, exit codes).
[[nodiscard]] int verification_exit_code(const VerificationResult& result);

}  // namespace tipforge
