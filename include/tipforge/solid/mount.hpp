#pragma once
/// \file
/// Gripper mount templates (templates/mounts/*.yaml, schema in docs/mounts.md): the tip body, the
/// T-slot that slides onto the finger's rail, the pad's place on the body and the transform from
/// the fingertip frame F to the gripper maker's tip frame T (docs/architecture.md, "Mount").
///
/// Frames: every length here is in mm in the tip frame T of the template (for the Baxter gripper
/// Rethink's tip frame: x across the finger, y from the finger face toward the object, z along the
/// finger toward its end). The rail is described as measured on the finger; the slot is derived
/// from it by offsetting it by the signed print clearance.

#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/mesh.hpp"
#include "tipforge/core/rigid_transform.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tipforge {

/// The finger's rail (an I-beam flange at the finger's end), in T. The rail's cross-section is
/// constant along z up to the finger's end at `end_z_mm`; the tip slides on from the end.
struct RailSpec {
  double centre_x_mm = 0;         ///< x of the rail's mid-plane (web, flange and ridge are centred on it)
  double web_width_mm = 0;        ///< web (the rail's stem) width along x, > 0
  double gusset_mm = 0;           ///< leg of the 45° gussets where the web meets the flange, ≥ 0 (0 = none)
  double flange_width_mm = 0;     ///< flange width along x, > web_width + 2·gusset
  double flange_bottom_y_mm = 0;  ///< y of the flange face toward the finger (the neck side)
  double flange_top_y_mm = 0;     ///< y of the flange face toward the object, > flange_bottom_y
  double ridge_width_mm = 0;      ///< ridge on the flange's outer face along x (0 = none), ≤ flange width
  double ridge_height_mm = 0;     ///< ridge height above flange_top_y, ≥ 0 (0 = none)
  double back_limit_y_mm = 0;     ///< highest y of the finger behind the tip (the other flange and its gussets)
  double end_z_mm = 0;            ///< z of the finger's end (highest point of the rail)
};

/// The T-slot in the tip, derived from the rail. Clearance is signed and per side, as designed:
/// positive = a gap, negative = a press fit. The default 0 suits TPU 95A, whose printed slot comes
/// out smaller than designed and grips the rail; rigid prints want 0.2 (docs/printing.md, "The
/// mount's clearance and minimum wall for TPU"). Nothing else holds the tip (docs/architecture.md,
/// "Mount").
struct SlotSpec {
  double clearance_mm = 0.0;   ///< signed gap between rail and slot on every face, as designed, |c| < 1
  double neck_depth_mm = 2.6;  ///< lip thickness: from the tip's back face to the chamber floor, > 0
  double cap_mm = 3.0;         ///< closed cap over the finger's end (the slot's top), > 0
  double min_wall_mm = 1.5;  ///< minimum material over the slot's highest point (toward the pad) and at its sides, > 0
};

/// The tip body: a box centred on the rail across, from the tip's back face to its front face,
/// whose top is the cap over the finger's end.
struct BodySpec {
  double width_mm = 15.0;   ///< extent along x, centred on rail.centre_x
  double length_mm = 36.0;  ///< extent along z, ending at the cap's top
};

/// The pad's nominal size and height limits. The pad's place on the body is the fingertip frame
/// origin (MountTemplate::fingertip_to_tip).
struct PadSpec {
  double width_mm = 15.0;       ///< nominal pad extent along X^F (used when a job does not give one)
  double length_mm = 20.0;      ///< nominal pad extent along Y^F
  double max_height_mm = 10.0;  ///< highest pad surface point allowed above the body's front face, > min_height
  double min_height_mm = 0.1;   ///< every pad point stays at least this far above the body's front face, > 0
};

/// How the tip attaches to the gripper (docs/mounts.md).
enum class MountKind {
  t_slot,  ///< the tip slides onto the finger's rail (Baxter): body box minus the T-slot of `rail`/`slot`
  block,   ///< the tip is a block of boxes screwed on (Franka finger, 2F-85 pad): `block`
};

/// The spellings of MountKind.
constexpr std::array<EnumName<MountKind>, 2> enum_names(MountKind) {
  return {{{MountKind::t_slot, "t_slot"}, {MountKind::block, "block"}}};
}

/// A box of a block mount's body, in T (mm), turned about its centre by `rotation`.
struct MountBox {
  std::string name;                                        ///< e.g. "screw mount"
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();     ///< centre in T, mm
  Eigen::Vector3d size_mm = Eigen::Vector3d::Ones();       ///< extents along the box's axes, mm, > 0
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the box's axes in T (URDF rpy in the template)
};

/// A screw hole cut into a block mount: a cylinder from `start_mm` along `axis`, with an optional
/// counterbore (a wider cylinder) at its start.
struct MountHole {
  std::string name;                                    ///< e.g. "screw 1"
  Eigen::Vector3d start_mm = Eigen::Vector3d::Zero();  ///< centre of the hole's entry, in T, mm
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();     ///< unit direction into the material
  double diameter_mm = 3.4;                            ///< hole diameter, mm, > 0
  double depth_mm = 5;                                 ///< hole depth from start along axis, mm, > 0
  double counterbore_diameter_mm = 0;                  ///< 0 = none; else > diameter_mm
  double counterbore_depth_mm = 0;                     ///< counterbore depth, mm, < depth_mm (0 = none)
};

/// The body of a block mount: the base box the pad sits on (axis-aligned in T, its +y face the
/// body's front face), further boxes unioned with it, and holes cut out of the union.
struct BlockSpec {
  Eigen::Vector3d base_centre_mm = Eigen::Vector3d::Zero();  ///< centre of the base box in T, mm
  Eigen::Vector3d base_size_mm = Eigen::Vector3d::Ones();    ///< its extents along x, y, z of T, mm, > 0
  std::vector<MountBox> boxes;                               ///< further parts, unioned with the base
  std::vector<MountHole> holes;                              ///< screw holes, cut from the union
};

/// How the tip sits on the maker's finger mesh, for `tipforge mount-check` (docs/mounts.md, "Fit").
struct MountFit {
  /// The maker's finger mesh frame M in T (p_T = rotation·p_M + translation): the frame of the
  /// mesh in the maker's description package, placed as the xacro places it. Default: L, the
  /// link frame (the inverse of link_frame).
  RigidTransform mesh_to_tip;
  /// Parts of the maker's mesh the tip replaces (e.g. the stock pad), in T: triangles with a vertex
  /// strictly inside are left out of the check. Empty = none.
  Eigen::AlignedBox3d replaced;
  /// Least distance the tip keeps to what stays of the maker's mesh, mm, |c| < 1. Negative: a
  /// designed press fit, the tip may overlap the mesh by at most −clearance_mm.
  double clearance_mm = 0;
};

/// A gripper mount: everything the solid stage needs besides the pad surface.
struct MountTemplate {
  int version = 1;                     ///< `tipforge_mount` schema version
  std::filesystem::path path;          ///< the file it was read from (empty when built in code)
  std::string name;                    ///< short name, e.g. "baxter_electric"
  std::string description;             ///< free text
  std::string tip_frame;               ///< name of the maker's tip frame T, free text
  MountKind kind = MountKind::t_slot;  ///< how the tip attaches
  BlockSpec block;                     ///< the body of a block mount (kind block only)
  /// T in the maker's link frame L, the frame the STL is written in (p_L = rotation·p_T +
  /// translation); identity when T is the maker's frame (Baxter).
  RigidTransform link_frame;
  MountFit fit;   ///< the fit on the maker's finger mesh (mount-check)
  RailSpec rail;  ///< the finger's rail, measured (kind t_slot only)
  SlotSpec slot;  ///< slot parameters
  BodySpec body;  ///< tip body
  PadSpec pad;    ///< pad size and height limits
  /// Fingertip frame F in T: p_T = rotation · p_F + translation. Its origin is the contact point of
  /// a flat tip (S = 0); its Z axis (the pad normal) must be T's +y, the body's front normal.
  RigidTransform fingertip_to_tip;
};

/// Reads and validates a mount template, then applies `overrides` (dotted key → YAML value text,
/// e.g. {"slot.clearance_mm", "-0.1"}) and validates again.
/// \throws IoError when the file cannot be read
/// \throws InvalidInput for bad YAML, a wrong `tipforge_mount` version, a missing, unknown or
///         duplicate key, a bad value or an inconsistent template (e.g. a slot that would cut into
///         the finger); the message names the file, the line and the key (for an override: the
///         override's key)
[[nodiscard]] MountTemplate load_mount_template(const std::filesystem::path& path,
                                                const std::map<std::string, std::string>& overrides = {});

/// Applies overrides to a template already loaded and validates the result (see load_mount_template).
/// \throws InvalidInput naming the override key for an unknown key, a bad value or an inconsistent result
void apply_mount_overrides(MountTemplate& mount, const std::map<std::string, std::string>& overrides);

/// Checks that a template describes a buildable tip: positive sizes, a slot that fits inside the
/// body with min_wall at its sides, a back face that clears rail.back_limit_y, an orthonormal
/// right-handed fingertip frame whose Z axis is +y of T and whose origin lies on the body's front.
/// \throws InvalidInput naming the template file and the offending key
void validate_mount_template(const MountTemplate& mount);

/// A solid in T moved into the maker's link frame (MountTemplate::link_frame): what the solid stage
/// writes, so the STL drops into the maker's description package.
[[nodiscard]] TriangleMesh mesh_in_link_frame(const MountTemplate& mount, TriangleMesh mesh_in_tip);

/// The inverse of mesh_in_link_frame: a tip STL as written, back in T.
[[nodiscard]] TriangleMesh mesh_in_tip_frame(const MountTemplate& mount, TriangleMesh mesh_in_link);

/// The tip body and its slot derived from a template, in T (mm).
struct MountGeometry {
  MountKind kind = MountKind::t_slot;  ///< the template's kind; a block has no slot (slot_profile empty)
  /// The slot's cross-section in the x-y plane of T, counter-clockwise seen from +z: the rail's
  /// envelope (web, gussets, flange, ridge) offset by the clearance, cut at the back face. The
  /// slot runs through the body from its bottom (open lower end) up to `slot_top_z`.
  std::vector<Eigen::Vector2d> slot_profile;
  double min_x = 0;            ///< body's side at −x
  double max_x = 0;            ///< body's side at +x
  double back_y = 0;           ///< body's back face (the neck opens here)
  double front_y = 0;          ///< body's front face: slot_roof_y + min_wall
  double bottom_z = 0;         ///< body's lower end (the slot is open here)
  double slot_top_z = 0;       ///< the slot's closed end: rail end + clearance
  double top_z = 0;            ///< body's top: slot_top_z + cap
  double slot_roof_y = 0;      ///< highest y of the slot (ridge channel roof, or chamber roof)
  double chamber_floor_y = 0;  ///< y of the chamber floor (flange bottom − clearance)
  double slot_area_mm2 = 0;    ///< area of slot_profile
  double volume_mm3 = 0;       ///< body box minus slot, analytic
};

/// Derives the body and slot from a (validated) template.
/// \throws InvalidInput as validate_mount_template
[[nodiscard]] MountGeometry mount_geometry(const MountTemplate& mount);

}  // namespace tipforge
