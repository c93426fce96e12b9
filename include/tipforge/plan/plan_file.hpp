#pragma once
/// \file
/// The verification's output files, one module for each schema (docs/verification.md, "Output
/// files"): OUT/plan.json (`tipforge.plan/1`, one object: the planned grasps of every pair and of
/// the flat baseline, with the search trace) and OUT/summary.json (`tipforge.plan-summary/1`, one
/// row per object and pair). Each has a writer and a reader over the types below; run_verification
/// computes these values and writes them with the writers.
///
/// What the files do not keep, so a read-back plan lacks it: the lines of the search that missed the
/// mesh (the reader restores their number per level as lines with hit = false and no angles), the
/// searched contacts beyond 0.1 µm (rounded), the opening range's closed_opening_mm, and the
/// options restarts, min/max_opening_mm (Ω1, Ω2 are in each plan's range).

#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/plan/plan_tip.hpp"
#include "tipforge/plan/planner.hpp"
#include "tipforge/stability/stability.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// The command that wrote a plan.json.
enum class VerifyCommand {
  plan,   ///< `tipforge plan`: tips from design.json
  check,  ///< `tipforge check`: tips from STL files
};

/// The spellings of VerifyCommand in plan.json (from_string / enum_name).
constexpr std::array<EnumName<VerifyCommand>, 2> enum_names(VerifyCommand) {
  return {{{VerifyCommand::plan, "plan"}, {VerifyCommand::check, "check"}}};
}

/// What picks a pair's grasp among the planner's candidates (plan.json's `options.objective`).
enum class PlanObjective {
  residual,   ///< the paper's: the lowest eq. 12 cost (plan_grasp's answer)
  stability,  ///< beyond the paper: of the best candidates by eq. 12, the one with the highest min_n
};

/// The spellings of PlanObjective in plan.json and on the command line (from_string / enum_name).
constexpr std::array<EnumName<PlanObjective>, 2> enum_names(PlanObjective) {
  return {{{PlanObjective::residual, "residual"}, {PlanObjective::stability, "stability"}}};
}

/// The object a plan.json is about.
struct PlanFileObject {
  std::string path;              ///< mesh file as given
  std::string name;              ///< file stem
  std::string unit = "mm";       ///< the unit as given
  double scale_to_mm = 1.0;      ///< file units → mm
  std::size_t triangles = 0;     ///< faces of the mesh
  bool closed = false;           ///< no boundary or non-manifold edge
  Eigen::AlignedBox3d bbox_mm;   ///< bounding box of the mesh, mm
  std::size_t cloud_points = 0;  ///< points of the sampled cloud P
};

/// The gripper a plan.json was planned with.
struct PlanFileGripper {
  std::string name;     ///< model name
  std::string file;     ///< model file
  int slot = 0;         ///< resolved slot
  std::string fingers;  ///< finger type
};

/// One tip as recorded in plan.json's tip_details.
struct PlanFileTip {
  std::string name;          ///< tip name
  std::string source;        ///< where it came from
  PadSize pad;               ///< w × l, mm
  double depth_mm = 0;       ///< h, mm
  double pad_shift_mm = 0;   ///< the solid stage's pad shift, mm
  double min_height_mm = 0;  ///< lowest S, mm
  double max_height_mm = 0;  ///< highest S, mm
  /// Origin of the fingertip frame F (the contact reference) in the tip frame T, mm.
  Eigen::Vector3d contact_reference_mm = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d body_box_tip_mm;  ///< the tip body box in T, mm
};

/// The record of a tip as plan.json keeps it.
[[nodiscard]] PlanFileTip plan_file_tip(const PlanTip& tip);

/// One planned pair: its tips, its plan (with diagnostics) and its PLY file name.
struct PlanFilePair {
  std::array<std::string, 2> tips;  ///< finger 1, finger 2
  GraspPlan plan;                   ///< the plan
  std::string ply;                  ///< PLY file name beside plan.json, empty when none
  /// The pull test of the plan (docs/stability.md); unset when not run (`--no-stability`, or an
  /// infeasible plan: then written as null).
  std::optional<StabilityResult> stability;
  std::optional<RobustnessResult> robustness;  ///< its perturbed executions; unset when not run
  bool stability_run = false;                  ///< the pull test was asked for (keys written)
};

/// The whole content of one plan.json.
struct PlanFile {
  std::string tipforge_version;                       ///< the writer's version
  VerifyCommand command = VerifyCommand::plan;        ///< the command
  std::string design;                                 ///< design.json path (plan) or empty (check)
  PlanFileObject object;                              ///< the object
  std::optional<PlanFileGripper> gripper;             ///< null without a gripper
  PlanOptions options;                                ///< planner options (see the file comment for what is not kept)
  PlanObjective objective = PlanObjective::residual;  ///< how each pair's grasp was chosen
  int objective_candidates = 16;                      ///< candidates pull-tested under PlanObjective::stability
  /// The job's hash as design.json records it (`tipforge plan`); empty for `tipforge check`.
  std::string job_hash;
  /// What the plan was made from, with content hashes: design.json (plan) or the tip STLs and
  /// solids.json (check), the object mesh, the gripper model.
  std::vector<InputRecord> inputs;
  double sampling_mm = 1.5;                         ///< cloud spacing, mm
  double tau_resolution_mm = 0.5;                   ///< τ spacing of the tips, mm
  std::vector<PlanFileTip> tips;                    ///< the pairs' tips, then the flat tip
  std::vector<PlanFilePair> pairs;                  ///< ≥ 1: the first at the top level, the others under other_pairs
  GraspPlan flat;                                   ///< the flat baseline's plan
  std::string flat_ply;                             ///< its PLY file name, empty when none
  std::optional<StabilityResult> flat_stability;    ///< the flat plan's pull test, as PlanFilePair::stability
  std::optional<RobustnessResult> flat_robustness;  ///< its perturbed executions
  bool stability_run = false;                       ///< the pull test was asked for (keys written)
  double prepare_seconds = 0;                       ///< loading and preparing the object, s
  double object_total_seconds = 0;                  ///< everything for this object, s
};

/// The text of plan.json for `file` (JSON, one-space indent, newline-terminated).
/// \throws InvalidInput when `file` has no pair
[[nodiscard]] std::string plan_json_text(const PlanFile& file);

/// Writes plan_json_text(file) to `path` atomically.
/// \throws InvalidInput as plan_json_text; IoError when the file cannot be written
void write_plan_json(const std::filesystem::path& path, const PlanFile& file);

/// Reads a plan.json written by write_plan_json.
/// \throws IoError when the file cannot be read; InvalidInput when it is not JSON, its schema is
///         not tipforge.plan/1, or a field is missing or of the wrong type (the message names the
///         file and the field's JSON pointer)
[[nodiscard]] PlanFile read_plan_json(const std::filesystem::path& path);

/// One row of summary.json.
struct PlanSummaryRow {
  std::string object;                      ///< object name
  std::string pair;                        ///< "A,B"
  bool feasible = false;                   ///< the pair's plan is feasible
  std::string reason;                      ///< why not
  std::optional<double> cost_mm2;          ///< its cost when feasible
  bool flat_feasible = false;              ///< the flat baseline's plan is feasible
  std::optional<double> flat_cost_mm2;     ///< its cost when feasible
  std::string plan;                        ///< the plan.json, relative to summary.json
  std::optional<double> stability_n;       ///< the pair's stability (min_n, N) when computed
  std::optional<double> flat_stability_n;  ///< the flat baseline's
  /// Position of the object in the whole batch (--objects), 0-based; unset in files written before
  /// sharding existed. merge_plan_shards orders by it.
  std::optional<std::size_t> object_index;
};

/// Which part of a batch a summary.json holds (`tipforge plan --shard I/N`): the objects whose
/// position k in the whole batch has k mod count = index.
struct PlanShard {
  std::size_t index = 0;    ///< I, 0 … count − 1
  std::size_t count = 1;    ///< N ≥ 1
  std::size_t objects = 0;  ///< objects in the whole batch (all shards)
};

/// A whole summary.json.
struct PlanSummary {
  std::vector<PlanSummaryRow> rows;  ///< one per object and pair
  std::optional<PlanShard> shard;    ///< set when the file is one shard of a batch
};

/// Writes OUT/summary.json (`tipforge.plan-summary/1`) atomically.
/// \throws IoError when the file cannot be written
void write_plan_summary_json(const std::filesystem::path& path, const std::vector<PlanSummaryRow>& rows,
                             const std::optional<PlanShard>& shard = std::nullopt);

/// Reads a summary.json written by write_plan_summary_json.
/// \throws IoError, InvalidInput as read_plan_json
[[nodiscard]] std::vector<PlanSummaryRow> read_plan_summary_json(const std::filesystem::path& path);

/// read_plan_summary_json with the file's shard block.
/// \throws IoError, InvalidInput as read_plan_json (also for a shard block with index ≥ count)
[[nodiscard]] PlanSummary read_plan_summary(const std::filesystem::path& path);

}  // namespace tipforge
