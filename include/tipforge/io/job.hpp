#pragma once
/// \file
/// Job files: YAML with a versioned schema (`tipforge_job: 1`), documented in docs/job-file.md.
/// Each stage reads its own section; unknown keys are errors. Lengths are in mm unless a key says
/// otherwise; grasp coordinates are in the object's mesh unit.

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tipforge {

/// Where a value came from in a job file, for error messages ("job.yaml:12: grasps[0].c1: ...").
struct SourceLocation {
  std::filesystem::path file;  ///< the job file
  int line = 0;                ///< 1-based line, 0 when unknown
  std::string key;             ///< key path of the entry, e.g. "objects[2].grasps[0]" (may be empty)
};

/// "file:line: key" (parts that are unknown are left out), the prefix of every job error message.
/// Later stages use it to report a problem with a job entry, e.g.
/// `format_location(grasp.where) + ": contact c1 is 7 mm off the surface"` gives
/// "job.yaml:12: objects[2].grasps[0]: contact c1 is 7 mm off the surface".
[[nodiscard]] std::string format_location(const SourceLocation& where);

/// One explicit example grasp of a parallel gripper, in the object's mesh coordinates and unit
/// as written in the job (convert with ObjectSpec::scale_to_mm).
struct GraspSpec {
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero();  ///< contact of finger 1 (mesh unit)
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero();  ///< contact of finger 2 (mesh unit)
  Eigen::Vector3d t = Eigen::Vector3d::UnitZ();  ///< finger pointing direction (any length > 0)
  std::string label;                             ///< free text (edge, corner, curved, ...), may be empty
  SourceLocation where;                          ///< location of this grasp in the job (or its grasps_file row)
  /// c1 and c2 only fix the closing line (a gripper pose given without a width): the contacts are
  /// where the line through them first and last meets the mesh, finger 1 on c1's side.
  bool contacts_on_line = false;
};

/// One training or test object: `objects[i]` of the job.
struct ObjectSpec {
  std::string name;            ///< unique name within the job (default: shape name or mesh file stem)
  std::filesystem::path mesh;  ///< absolute path (the job gives it relative to the job file); empty when `shape` is set
  std::string shape;           ///< built-in training shape (see geometry/shapes.hpp) instead of `mesh`, e.g. "box"
  std::string unit = "mm";     ///< unit as written: m, cm, mm or a number
  double scale_to_mm = 1.0;    ///< parsed unit; for a built-in shape, its `scale` (1 when not given)
  std::vector<GraspSpec> grasps;      ///< explicit example grasps (may be empty), those of `grasps_file` last
  std::filesystem::path grasps_file;  ///< `grasps_file` the grasps were also read from, absolute (empty = none)
  std::optional<int> auto_grasps;     ///< `auto: N`; automatic grasps also when `grasps` is empty
  SourceLocation where;               ///< location of this object in the job
};

/// `fingertip` section: pad size and sampling (the contact area cuboid ψ of eq. 1,
/// docs/architecture.md, "Contact area").
struct FingertipSpec {
  double width_mm = 15.0;    ///< w: pad extent along X^F
  double length_mm = 20.0;   ///< l: pad extent along Y^F (finger direction)
  double depth_mm = 10.0;    ///< h: cuboid depth along Z^F, |z| ≤ h/2
  double sampling_mm = 0.5;  ///< surface sampling spacing of the objects
  bool blue_noise = false;   ///< Poisson-disk sample elimination for the object clouds
};

/// `grasping` section: the gripper's opening range and tolerances used for automatic grasps.
struct GraspingSpec {
  double min_opening_mm = 5.0;       ///< Ω1
  double max_opening_mm = 80.0;      ///< Ω2
  double antipodal_tolerance = 0.3;  ///< ε in |n1 + n2| ≤ ε
  double snap_warning_mm = 1.0;      ///< warn when a given contact is farther than this from the surface
  double snap_limit_mm = 5.0;        ///< error when farther than this
  int min_area_points = 50;          ///< a contact area with fewer points is an input error
};

/// `cluster` section.
struct ClusterSpec {
  int k_max = 6;                     ///< largest K tried (capped at the number of areas)
  std::optional<int> k;              ///< fixed K instead of the elbow
  std::string search = "automatic";  ///< "automatic" (default), "branch_and_bound", "branch_and_price", "uniform_cost"
  std::optional<long long> node_limit;  ///< stop after this many expanded nodes per K
  std::optional<double> time_limit_s;   ///< stop after this many seconds per K
  std::optional<double> gap;            ///< stop a K within this relative gap (ClusteringOptions::relative_gap_goal)
};

/// `fit` section: surface fitting (paper §IV); see FitOptions in tipforge/fit/surface_fit.hpp.
struct FitSpec {
  std::string parameterisation = "height_field";  ///< "height_field" (16 heights) or "paper" (48 coordinates)
  double resolution_mm = 0.25;                    ///< spacing of the discretised surface τ(ρ)
  int max_outer_rounds = 10;                      ///< re-matching rounds
  int max_inner_evaluations = 40;                 ///< SLSQP evaluations per round (FitOptions default)
  double outer_tolerance = 1e-4;                  ///< stop when a round improves eq. 10 by less (relative)
  std::optional<double> smoothness;  ///< FitOptions::smoothness_weight (≥ 0, 0 = eq. 10 alone); unset = its default
  /// PrintedPadOptions::falloff: what the printed pad falls off from outside the support, "rim"
  /// (default) or "surface"; unset = its default.
  std::optional<std::string> falloff;
  /// PrintedPadOptions::falloff_mm: the fall-off's width, mm (> 0); unset = its default.
  std::optional<double> falloff_mm;
};

/// `solid` section: the printable solid (docs/mounts.md).
struct SolidSpec {
  std::string mount =
      "baxter_electric";            ///< template name under templates/mounts/ or a .yaml path (relative to the job)
  double resolution_mm = 0.2;       ///< print resolution of the pad surface
  std::string thin_wall = "shift";  ///< "shift" the surface outward or "fail" when the wall over the slot is too thin
  double density_kg_m3 = 1210.0;    ///< density of the printed material for the URDF's mass and inertia (TPU 95A)
  std::vector<std::pair<std::string, std::string>> mount_overrides;  ///< `overrides`: dotted key → YAML value text
  SourceLocation where;                                              ///< location of the section
};

/// Most example grasps one job may ask for, explicit plus automatic (`auto`, and 2 per object that
/// gives neither): 250 grasps are 500 contact areas, whose difference matrix (quadratic in the
/// areas) takes about 18 s on two cores (extrapolated from contact_bench). See docs/job-file.md.
inline constexpr int max_job_grasps = 250;

/// A whole job.
struct Job {
  int version = 1;                  ///< `tipforge_job`
  std::filesystem::path path;       ///< the job file, absolute
  std::uint64_t seed = 1;           ///< `seed`: every random choice of every stage derives from it
  std::vector<ObjectSpec> objects;  ///< `objects`
  FingertipSpec fingertip;          ///< `fingertip`
  GraspingSpec grasping;            ///< `grasping`
  ClusterSpec cluster;              ///< `cluster`
  FitSpec fit;                      ///< `fit`
  SolidSpec solid;                  ///< `solid`
  std::string hash;                 ///< FNV-1a 64 of the job file's bytes, 16 lower-case hex digits
};

/// Reads and validates a job file (schema: docs/job-file.md). Mesh paths are resolved against
/// the job file's folder and must name existing files; object names default to the shape name
/// or the mesh file's stem and must be unique; every grasp's opening |c1 − c2| (in mm) must lie
/// in [grasping.min_opening, grasping.max_opening].
/// \param path the job file
/// \param known_shapes when not empty, the valid values of `shape:` (the CLI passes
///        training_shape_names() of tipforge/geometry/shapes.hpp; io does not depend on geometry)
/// \throws IoError when the file cannot be read, is not a regular file (FIFO, device) or is larger
///         than 4 MiB
/// \throws InvalidInput when its aliases expand past 16 MiB or it asks for more than
///         max_job_grasps grasps
/// \throws InvalidInput for bad YAML, a wrong version, a missing, unknown or duplicate key, a bad
///         value, a duplicate object name or a missing mesh file; the message starts with
///         "file:line: key.path: " and says what was expected (and the closest known key for a typo)
[[nodiscard]] Job load_job(const std::filesystem::path& path, const std::vector<std::string>& known_shapes = {});

}  // namespace tipforge
