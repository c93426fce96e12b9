#pragma once
/// \file
/// Parallel-gripper models (templates/grippers/*.yaml, schema in docs/verification.md): finger
/// travel, finger slots, finger types, collision boxes, and the pad-to-pad opening range Ω1 … Ω2
/// of eq. 11 for a chosen configuration and pair of tips.
///
/// Frames (mm): G, the gripper frame, lies on the mid-plane between the fingers with y along the
/// finger motion (finger 2, Rethink's left finger, on +y) and z from the palm toward the
/// fingertips. T, a finger's tip frame (the frame of templates/mounts/ and of the tip STLs): x
/// across the finger, y toward the object, z along the finger. Finger 1's T is G moved to
/// y = −offset; finger 2's T is G turned half a turn about z and moved to y = +offset, with
/// offset = tip_offset_mm + slot_step_mm·(slot − 1) + travel.

#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/rigid_transform.hpp"

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// A box of a gripper part in the frame it is given in (T for finger parts, G for the base, the
/// link frame for four-bar links), mm: axis-aligned unless `rotation` turns it about its centre.
struct GripperBox {
  std::string name;                                     ///< e.g. "finger", "knuckle", "base"
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  ///< box centre, mm
  Eigen::Vector3d size_mm = Eigen::Vector3d::Ones();    ///< full extents along the box's own axes, mm, > 0
  /// The box's axes in its frame: R = Rz(yaw)·Ry(pitch)·Rx(roll) of the template's `rpy_rad`
  /// (URDF's convention), identity when none is given.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// How the fingers move (docs/grippers.md).
enum class GripperKinematics {
  prismatic,  ///< each finger slides along y of G: the tip frames move by the travel, nothing else
  four_bar,   ///< parallel four-bar: the fingertip link translates on an arc about the knuckle pivot
};

/// The spellings of GripperKinematics.
constexpr std::array<EnumName<GripperKinematics>, 2> enum_names(GripperKinematics) {
  return {{{GripperKinematics::prismatic, "prismatic"}, {GripperKinematics::four_bar, "four_bar"}}};
}

/// A link of a four-bar finger that turns with the knuckle angle (outer knuckle with the finger
/// bar, inner knuckle): its boxes in the link frame, which has G's axes at θ = 0 and turns by θ about
/// the pivot's x axis (finger 2, on +y; finger 1 is its half-turn about z of G).
struct FourBarLink {
  std::string name;                                    ///< e.g. "outer_knuckle"
  Eigen::Vector2d pivot_mm = Eigen::Vector2d::Zero();  ///< (y, z) of the link's joint in G, finger 2
  std::vector<GripperBox> boxes;                       ///< collision boxes in the link frame, mm
};

/// The parallel four-bar of an adaptive gripper (e.g. Robotiq 2F-85): finger 2's fingertip link
/// origin is at pivot + Rx(θ)·crank in the y-z plane of G, with its axes fixed (the links stay
/// parallel); θ runs from `open_rad` to `closed_rad`.
struct FourBarSpec {
  Eigen::Vector2d pivot_mm = Eigen::Vector2d::Zero();  ///< (y, z) of the driven knuckle joint in G, mm
  Eigen::Vector2d crank_mm =
      Eigen::Vector2d::Zero();     ///< (y, z) from that pivot to the fingertip link origin at θ = 0, mm
  double open_rad = 0;             ///< knuckle angle with the fingers fully open, rad
  double closed_rad = 0;           ///< knuckle angle with the fingers closed, rad
  std::vector<FourBarLink> links;  ///< links that turn with θ, for collisions
};

/// One finger type (e.g. standard narrow or wide): where its tip frame sits and its collision boxes.
struct FingerType {
  std::string name;         ///< key in the template, e.g. "narrow"
  std::string description;  ///< free text
  /// |y| of the tip frame T in G in slot 1 with the fingers closed (travel 0); for a four-bar, T's
  /// offset along y of G from the fingertip link origin (0 when T sits on that origin)
  double tip_offset_mm = 0;
  std::vector<GripperBox> boxes;  ///< the finger's convex collision boxes, in T
};

/// A parallel-gripper model read from templates/grippers/<name>.yaml.
struct GripperModel {
  int version = 1;             ///< `tipforge_gripper` schema version
  std::filesystem::path path;  ///< file it was read from (empty when built in code)
  std::string name;            ///< short name, e.g. "baxter_electric"
  std::string description;     ///< free text
  std::string mount;           ///< mount template the tips slide onto (name under templates/mounts/)
  GripperKinematics kinematics = GripperKinematics::prismatic;  ///< how the fingers move
  FourBarSpec four_bar;  ///< the linkage when kinematics is four_bar (unused otherwise)
  /// Each finger's travel from closed, lower limit, mm (≥ 0): the lateral motion of its tip frame
  /// along y of G. For a four-bar it is derived from the knuckle angles (0 at closed_rad).
  double travel_min_mm = 0;
  double travel_max_mm = 0;  ///< upper limit, mm (> travel_min_mm); four-bar: at open_rad
  /// Grip force per finger, N (> 0), the pull test's F (docs/stability.md): Baxter 20 N, the
  /// finger joints' effort limit in rethink_electric_gripper.xacro. 0 when the template gives none.
  double grip_force_n = 0;
  int slot_count = 1;                  ///< finger slots on the base, numbered 1 … slot_count
  double slot_step_mm = 0;             ///< each finger sits this much further out per slot, mm (≥ 0)
  int default_slot = 1;                ///< slot used when none is chosen
  std::vector<FingerType> fingers;     ///< finger types, in file order
  std::string default_fingers;         ///< finger type used when none is chosen
  std::vector<GripperBox> base_boxes;  ///< convex collision boxes of the base (palm), in G
};

/// A chosen configuration of a gripper: the slot and the finger type.
struct GripperConfiguration {
  int slot = 0;         ///< 1 … slot_count; 0 = the model's default slot
  std::string fingers;  ///< finger type name; empty = the model's default
};

/// Reads and validates a gripper template. Every key is checked like a job file: unknown, duplicate,
/// missing or mistyped keys are errors naming the file, the line and the key (with a "did you mean"
/// for a typo).
/// \throws IoError when the file cannot be read
/// \throws InvalidInput for bad YAML, a wrong `tipforge_gripper` version, a bad key or value, or an
///         inconsistent model (travel_max ≤ travel_min, default slot out of range, unknown default
///         finger type, a box with a non-positive size, a grip force ≤ 0)
[[nodiscard]] GripperModel load_gripper_model(const std::filesystem::path& path);

/// Checks a model built in code as load_gripper_model does.
/// \throws InvalidInput naming the model and the offending field
void validate_gripper_model(const GripperModel& model);

/// The finger type of a configuration (the default when `config.fingers` is empty).
/// \throws InvalidInput naming the model and listing its finger types when there is none such
[[nodiscard]] const FingerType& finger_type(const GripperModel& model, const GripperConfiguration& config);

/// The configuration's slot (the default when `config.slot` is 0).
/// \throws InvalidInput naming the model when the slot is outside 1 … slot_count
[[nodiscard]] int resolved_slot(const GripperModel& model, const GripperConfiguration& config);

/// |y| of each finger's tip frame T in G at finger travel `travel_mm` (mm):
/// tip_offset + slot_step·(slot − 1) + travel.
/// \throws InvalidInput as finger_type and resolved_slot
[[nodiscard]] double tip_frame_offset(const GripperModel& model, const GripperConfiguration& config, double travel_mm);

/// Knuckle angle θ (rad) of a four-bar model at finger travel `travel_mm` (not clamped to the
/// limits): the inverse of travel = y(θ) − y(closed_rad), y(θ) = pivot_y + crank_y·cos θ − crank_z·sin θ.
/// \throws InvalidInput for a prismatic model or a travel no angle reaches
[[nodiscard]] double knuckle_angle(const GripperModel& model, double travel_mm);

/// z in G of the tip frames' origins at finger travel `travel_mm`, mm: 0 for a prismatic model
/// (G is level with them); for a four-bar, pivot_z + crank_y·sin θ + crank_z·cos θ at θ = knuckle_angle.
/// \throws InvalidInput as knuckle_angle
[[nodiscard]] double tip_frame_height(const GripperModel& model, double travel_mm);

/// Tip frame T of finger `finger` (1 or 2) in G at finger travel `travel_mm`: finger 1 at
/// y = −offset with T's axes those of G; finger 2 at y = +offset turned half a turn about z; both at
/// z = tip_frame_height (the pad of a four-bar gripper moves along the finger as it opens).
/// \throws InvalidInput for a finger other than 1 or 2, or as tip_frame_offset
[[nodiscard]] RigidTransform tip_frame_in_gripper(const GripperModel& model, const GripperConfiguration& config,
                                                  int finger, double travel_mm);

/// A four-bar link's box placed for a finger and travel: `frame` is the link frame in G.
struct PlacedGripperBox {
  std::string name;      ///< "<link>: <box>"
  RigidTransform frame;  ///< link frame → G, mm
  GripperBox box;        ///< the box in the link frame
};

/// The boxes of the four-bar links of finger `finger` at travel `travel_mm` (empty for a prismatic
/// model), for the planner's collision check.
/// \throws InvalidInput as tip_frame_in_gripper
[[nodiscard]] std::vector<PlacedGripperBox> linkage_boxes(const GripperModel& model, int finger, double travel_mm);

/// The pad-to-pad opening range of a configuration for a pair of tips (eq. 11's Ω1, Ω2).
struct OpeningRange {
  double min_mm = 0;  ///< Ω1: contact-to-contact distance with the fingers at their lower travel (≥ 0)
  double max_mm = 0;  ///< Ω2: the same at their upper travel
  /// Distance between the two tips' contact references at travel 0 minus 2·travel, mm: the
  /// opening is closed_opening_mm + 2·travel (may be negative: the tips would meet before closing).
  double closed_opening_mm = 0;
  /// Lateral offset between the two contact references across the fingers (along x of G), mm:
  /// the planned contacts lie on one line, so each pad sits half of this off its contact.
  double misalignment_mm = 0;
};

/// Ω1 … Ω2 for tips whose contact reference (the origin of the fingertip frame F, where the planner
/// puts the contact point) is at `f1_to_tip` / `f2_to_tip` (F → T of each tip, mm). Along y of G the
/// references are (offset − y1) and (offset − y2) from the mid-plane, y_i the reference's y in T, so
/// the opening is 2·offset − y1 − y2: the tips' own pad height (the reference's height above the
/// finger face, including any pad shift of the solid stage) is accounted for.
/// Ω1 is clamped at 0 (the pads meet); the tips touching each other is a collision check.
/// \throws InvalidInput as tip_frame_offset
[[nodiscard]] OpeningRange opening_range(const GripperModel& model, const GripperConfiguration& config,
                                         const RigidTransform& f1_to_tip, const RigidTransform& f2_to_tip);

/// Finger travel (mm) that opens the pads to `width_mm` for the tips of opening_range(): the
/// inverse of opening = closed_opening + 2·travel. Not clamped to the travel limits.
[[nodiscard]] double travel_for_opening(const OpeningRange& range, double width_mm);

}  // namespace tipforge
