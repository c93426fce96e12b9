#pragma once
/// \file
/// ROS descriptions of a printed tip (docs/ros.md): a URDF robot of the finger and the tip (the
/// tip's link and joint are the snippet to paste into a robot description) and a xacro macro that
/// mounts the tip on the finger as the gripper maker's description does (Baxter: a drop-in for
/// rethink_ee_description's fingertip macros). Mesh in mm with scale 0.001; the collision box is
/// the tip's bounding box; mass and inertia from the solid's volume and a stated density.

#include "tipforge/core/mesh.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string>

namespace tipforge {

/// Density of TPU 95A (kg/m³): 1.21 g/cm³, within the 1.20–1.22 g/cm³ that TPU 95A filament
/// datasheets give (docs/ros.md). The tip is taken as solid; a print with sparse infill weighs less.
inline constexpr double tpu95a_density_kg_m3 = 1210.0;

/// Mass properties of a closed, outward-oriented mesh of uniform density, in SI units.
struct MassProperties {
  double volume_m3 = 0;                                ///< volume, m³ (> 0)
  double mass_kg = 0;                                  ///< volume · density, kg
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  ///< centre of mass in the mesh frame, m
  Eigen::Matrix3d inertia_kg_m2 =
      Eigen::Matrix3d::Zero();  ///< inertia tensor about the centre of mass, mesh axes, kg·m²
};

/// Mass properties of `mesh_mm` (mm) at `density_kg_m3`, exact for the polyhedron (signed
/// tetrahedra from the origin, divergence theorem).
/// \throws InvalidInput when the density is not positive and finite, or the mesh encloses no
///         positive volume (open, inward-oriented or empty)
[[nodiscard]] MassProperties mass_properties(const TriangleMesh& mesh_mm, double density_kg_m3);

/// How the tip's files are written.
struct UrdfOptions {
  double density_kg_m3 = tpu95a_density_kg_m3;  ///< density of the printed material, kg/m³
  /// URI of the folder the tip's STL is installed in, without the trailing '/': the meshes' filename
  /// is this + "/" + the STL's file name. Empty = the maker's description's fingertip meshes folder
  /// (Baxter: package://rethink_ee_description/meshes/electric_gripper/fingers).
  std::string mesh_folder_uri;
};

/// The files written for one tip.
struct UrdfFiles {
  std::filesystem::path urdf;           ///< `tip_<name>.urdf`: a robot of the finger and the tip
  std::filesystem::path xacro;          ///< `tip_<name>.xacro`: the macro mounting the tip on a finger
  MassProperties mass;                  ///< what the inertial blocks say (SI)
  Eigen::AlignedBox3d collision_box_m;  ///< the collision box, tip frame T, m
};

/// Writes `dir`/tip_<name>.urdf and `dir`/tip_<name>.xacro (atomically) for a tip whose solid is
/// `tip_mm` (mm, in the mount's tip frame T) and whose STL is called `stl_file_name`.
/// For the mount `baxter_electric` the URDF is the right standard_narrow finger
/// (`right_gripper_r_finger`, its collision box and inertial from standard_narrow.xacro) with the
/// tip as `right_gripper_r_finger_tip` on a fixed joint at (0, −finger_width, finger_length) =
/// (0, −0.01725, 0.075) m, and the xacro defines `finger_tip_xacro` (params `parent_link reflect
/// grasp *joint_origin`) exactly as rethink_ee_description's fingertip files do, so that
/// `finger_tip:=tip_<name>` selects it. For another mount the URDF attaches the tip to a link
/// `finger` at its origin (T = the finger link's frame) and the macro is `tipforge_tip_<name>`
/// (params `parent_link *joint_origin`).
/// \throws InvalidInput for a bad name, density or mesh (as mass_properties)
/// \throws IoError when a file cannot be written
UrdfFiles write_tip_urdf(const std::filesystem::path& dir, const std::string& name, const std::string& stl_file_name,
                         const TriangleMesh& tip_mm, const std::string& mount_name, const UrdfOptions& options = {});

}  // namespace tipforge
