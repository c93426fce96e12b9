// tipforge mount-check --mount NAME --gripper NAME --finger MESH [--unit U] [--tip TIP.stl]
// [--tip-unit U] [--pad-offset MM]: the tip (default: the mount's flat tip) on the maker's finger
// mesh as the xacro places it; intersection, clearance and the opening range (check_mount_fit).
// Exit 4 when they collide or the stated clearance is not kept.

#include "tipforge/plan/mount_check.hpp"
#include "commands.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "verify_cli.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

namespace tipforge::cli {
namespace {

struct MountCheckCliOptions {
  std::string mount;            ///< mount template name or .yaml (default: the gripper's)
  std::string gripper;          ///< gripper model name or .yaml
  std::string finger;           ///< the maker's finger mesh
  std::string unit = "m";       ///< the finger mesh's unit (maker's description packages: metres)
  std::string tip;              ///< a tip STL as written (link frame, mm); empty = the flat tip
  std::string tip_unit = "mm";  ///< the tip STL's unit
  MountCheckOptions check;      ///< library options (pad offset)
};

std::string mm(double v) {
  return format_number(v, 3, NumberStyle::fixed) + " mm";
}

void print_result(std::ostream& out, const MountCheckCliOptions& o, const MountTemplate& mount,
                  const MountCheckResult& r) {
  const auto row = [&out](const std::string& key, const std::string& value) {
    out << std::left << std::setw(28) << key << value << '\n';
  };
  row("mount", mount.path.string());
  row("finger mesh", o.finger + " (" + std::to_string(r.finger_triangles) + " triangles, " +
                         std::to_string(r.kept_triangles) + " checked, the rest replaced by the tip)");
  row("tip", (o.tip.empty() ? std::string("flat tip of the mount") : o.tip) + " (" + std::to_string(r.tip_triangles) +
                 " triangles)");
  if (!r.intersects) {
    row("intersection", "none");
  } else if (r.stated_clearance_mm < 0) {
    row("intersection", "press fit: they overlap by " + mm(r.overlap_mm) + " (stated at most " +
                            mm(-r.stated_clearance_mm) + ": " + (r.clearance_kept ? "kept" : "NOT kept, they collide") +
                            ")");
  } else {
    row("intersection", "YES: the tip and the finger collide (overlap " + mm(r.overlap_mm) + ")");
  }
  const auto point = [](const Eigen::Vector3d& p) {
    return "[" + format_number(p.x(), 3) + ", " + format_number(p.y(), 3) + ", " + format_number(p.z(), 3) + "]";
  };
  if (r.kept_triangles == 0) {
    row("clearance", "not measured: the tip replaces every part of this mesh");
  } else if (r.intersects) {
    row("deepest overlap (T, mm)", point(r.closest_tip));
  } else {
    row("clearance", mm(r.clearance_mm) + " (stated " + mm(r.stated_clearance_mm) + ": " +
                         (r.clearance_kept ? "kept" : "NOT kept") + ")");
    row("closest points (T, mm)", "tip " + point(r.closest_tip) + ", finger " + point(r.closest_finger));
  }
  row("opening range (pad to pad)", mm(r.range.min_mm) + " ... " + mm(r.range.max_mm));
}

}  // namespace

void add_mount_check_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<MountCheckCliOptions>();
  CLI::App* command = app.add_subcommand(
      "mount-check",
      "Check a tip on the maker's finger mesh: intersection, clearance, opening range (exit 4: collide)");
  command->add_option("--gripper", options->gripper, "Gripper model: a name under templates/grippers/ or a .yaml")
      ->required();
  command->add_option("--mount", options->mount, "Mount template (default: the gripper's)");
  command->add_option("--finger", options->finger, "The maker's finger mesh (see the mount's fit section)")->required();
  command->add_option("--unit", options->unit, "Unit of the finger mesh: m, cm, mm or a scale to mm")
      ->capture_default_str();
  command->add_option("--tip", options->tip, "A tip STL as tipforge writes it (link frame); default: the flat tip");
  command->add_option("--tip-unit", options->tip_unit, "Unit of the tip STL")->capture_default_str();
  command
      ->add_option("--pad-offset", options->check.pad_offset_mm,
                   "The tip's pad shift, mm (solids.json pad_shift_mm), for the opening range")
      ->capture_default_str();
  command->callback([options, &context] {
    context.action = [options, &context] {
      const MountCheckCliOptions& o = *options;
      const GripperModel gripper =
          load_gripper_model(resolve_template(o.gripper, TemplateKind::gripper, "--gripper", context));
      const std::string mount_name = o.mount.empty() ? gripper.mount : o.mount;
      const MountTemplate mount =
          load_mount_template(resolve_template(mount_name, TemplateKind::mount, "--mount", context));
      const TriangleMesh finger = load_mesh(o.finger, parse_length_unit(o.unit, "--unit")).mesh;
      MountCheckOptions check = o.check;
      if (!o.tip.empty()) {
        check.tip = mesh_in_tip_frame(mount, load_mesh(o.tip, parse_length_unit(o.tip_unit, "--tip-unit")).mesh);
      }
      const MountCheckResult result = check_mount_fit(mount, gripper, GripperConfiguration{}, finger, check);
      print_result(std::cout, o, mount, result);
      return result.collides() || !result.clearance_kept ? 4 : 0;
    };
  });
}

}  // namespace tipforge::cli
