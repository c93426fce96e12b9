#pragma once
/// \file
/// Example grasps imported from a file (`objects[i].grasps_file` of a job, docs/job-file.md,
/// "Grasp files"): CSV or JSON rows of contacts c1, c2, t, or of 4×4 gripper poses with an optional
/// opening width, in a stated length unit. Every error names the file, the row (and its line for
/// CSV) and the field.

#include "tipforge/io/job.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// Where the contacts lie in a gripper pose's frame P (the "TCP convention" of the planner that
/// wrote the poses). The defaults are tipforge's gripper frame G (docs/verification.md, "Gripper
/// models": y along the finger motion with finger 2 on +y, z from the palm toward the fingertips)
/// with P's origin midway between the two contacts.
struct PoseConvention {
  /// Unit vector in P along which the fingers close; finger 2 sits on its + side, so its contact
  /// c2 = centre + (width/2)·closing and c1 = centre − (width/2)·closing.
  Eigen::Vector3d closing = Eigen::Vector3d::UnitY();
  /// Unit vector in P from the palm toward the fingertips: the finger direction t of the grasp.
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();
  /// The point midway between the contacts, in P, in the grasp file's unit (e.g. Franka's hand
  /// frame: [0, 0, 0.1034] m, franka_description's panda_hand_tcp).
  Eigen::Vector3d contact_centre = Eigen::Vector3d::Zero();
};

/// `objects[i].grasps_file` of a job: which file, its unit and its pose convention.
struct GraspsFileSpec {
  std::filesystem::path path;  ///< the CSV (.csv) or JSON (.json) file, absolute
  /// Unit of the file's coordinates and widths as written (m, cm, mm, in or a number); empty = the
  /// object's unit.
  std::string unit;
  double scale_to_mm = 0;  ///< parsed `unit`; 0 = the object's unit
  PoseConvention pose;     ///< how pose rows place the contacts
  SourceLocation where;    ///< the `grasps_file` entry in the job
};

/// Most rows a grasp file may hold: a job takes at most max_job_grasps grasps in all.
inline constexpr int max_grasps_file_rows = max_job_grasps;

/// Reads the grasp rows of `spec.path` as GraspSpecs in the object's mesh unit (coordinates are
/// multiplied by spec.scale_to_mm / object_scale_to_mm).
///
/// CSV: `#` comment lines and blank lines are skipped; the first other line is the header naming
/// the columns, in any order: either contacts `c1x c1y c1z c2x c2y c2z tx ty tz`, or a pose
/// `m00 … m23` (row-major; the last row `m30 … m33` may be given and must be 0 0 0 1) with an
/// optional `width`; `label` is optional in both. Fields may be quoted with `"`.
/// JSON: a list of rows, or {"unit": U, "grasps": [rows]}; a row is {"c1": [x,y,z], "c2": …,
/// "t": …, "label": …} or {"pose": 4×4 (or 3×4) nested rows or 16 numbers row-major, "width": w,
/// "label": …}. A "unit" in the file must agree with `spec.unit` when both are given.
/// A pose row turns into c1, c2 = centre ∓ (width/2)·closing and t = approach (all rotated into the
/// object frame); without a width, GraspSpec::contacts_on_line is set and the contacts are where
/// the closing line first and last meets the mesh (snap_grasp of tipforge/contact/example_grasps.hpp).
/// \pre object_scale_to_mm > 0
/// \throws IoError when the file cannot be read or is larger than 4 MiB
/// \throws InvalidInput for an unknown extension, malformed CSV or JSON, an unknown, missing or
///         repeated column or key, a value that is not a finite number, a pose whose rotation is not
///         a rotation (|RᵀR − I| > 1e-3 or det R < 0), a width ≤ 0, c1 = c2, t parallel to c2 − c1,
///         no rows, more than max_grasps_file_rows rows, or a unit that disagrees; the message starts
///         with "file:line: row N: field:" (CSV) or "file: grasps[N].field:" (JSON)
[[nodiscard]] std::vector<GraspSpec> read_grasps_file(const GraspsFileSpec& spec, double object_scale_to_mm);

}  // namespace tipforge
