// tipforge check --tip A.stl [--tip B.stl] --object MESH … --out OUT: the verification of
// `tipforge plan` for printed tips read from STL files in the mount's tip frame (ours, or any design
// in Rethink's tip frame): the pad surface is recovered by casting rays onto the STL, then planned
// against the flat-tip baseline on the same mount.

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/stage_files/design_file.hpp"
#include "tipforge/stage_files/provenance.hpp"
#include "tipforge/stage_files/solids_file.hpp"
#include "verify_cli.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <system_error>

namespace tipforge::cli {
namespace {

struct CheckCommandOptions {
  VerifyCliOptions verify;
  std::vector<std::string> tips;        ///< --tip (one or two STL files)
  std::string tip_unit = "mm";          ///< --tip-unit
  std::vector<std::string> pad_offset;  ///< --pad-offset, per tip: mm, "centre" or "auto"
  std::vector<double> pad;              ///< --pad W,L
  double depth = 10;                    ///< --depth
};

/// The pad shift `tipforge solid` recorded for this STL in solids.json beside it, if any.
std::optional<double> recorded_shift(const std::filesystem::path& stl) {
  std::error_code ec;
  const std::filesystem::path file = stl.parent_path() / "solids.json";
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  std::optional<SolidsFile> solids;
  try {
    solids = load_solids(file);
  } catch (const InvalidInput& e) {
    log_warning(file.string() + ": not a readable solids.json (" + e.what() + "); pad shift of " + stl.string() +
                " not taken from it");
    return std::nullopt;
  }
  const SolidsFileTip* tip = find_solid_by_stl(*solids, stl.filename().string());
  if (tip == nullptr) return std::nullopt;
  // Another run's STL under the same name would get this run's shift: refuse (give --pad-offset).
  check_file_hash(stl, tip->stl_hash, file.string() + ": the stl_hash of " + tip->stl);
  return tip->pad_shift_mm;
}

/// The words --pad-offset takes besides a number.
enum class PadOffsetWord {
  automatic,  ///< "auto": the shift solids.json records, else 0
  centre,     ///< "centre" (or "center"): the pad's centre height
};

constexpr std::array<EnumName<PadOffsetWord>, 3> enum_names(PadOffsetWord) {
  return {{{PadOffsetWord::automatic, "auto"}, {PadOffsetWord::centre, "centre"}, {PadOffsetWord::centre, "center"}}};
}

/// The word `text` names, if any (else it should be a number).
std::optional<PadOffsetWord> pad_offset_word(const std::string& text) {
  for (const auto& entry : enum_names(PadOffsetWord{})) {
    if (entry.name == text) return entry.value;
  }
  return std::nullopt;
}

StlPadReference parse_reference(const std::string& text, const std::string& tip, const std::filesystem::path& stl) {
  StlPadReference reference;
  const std::optional<PadOffsetWord> word = pad_offset_word(text);
  if (word == PadOffsetWord::automatic) {
    if (const std::optional<double> shift = recorded_shift(stl)) {
      reference.offset_mm = *shift;
      log_info("tip " + tip + ": pad shift " + std::to_string(*shift) + " mm from " +
               (stl.parent_path() / "solids.json").string());
    }
    return reference;
  }
  if (word == PadOffsetWord::centre) {
    reference.at_pad_centre = true;
    return reference;
  }
  std::istringstream in(text);
  double value = 0;
  if (!(in >> value) || !(in >> std::ws).eof() || !std::isfinite(value)) {
    throw InvalidInput("--pad-offset: expected a number (mm), 'centre' or 'auto' for tip " + tip + ", got '" + text +
                       "'");
  }
  reference.offset_mm = value;
  return reference;
}

/// The support design.json records for the tip of this STL (issue 13), so that `check` counts
/// residuals and the pad offset's mean on the same points as `plan`: only when solids.json beside
/// the STL names it (hash-checked by recorded_shift) and records a "design" input whose bytes are
/// still those of the design.json it names. Otherwise none: every pad point counts.
std::shared_ptr<const PadSupport> recorded_support(const std::filesystem::path& stl, const std::string& tip) {
  std::error_code ec;
  const std::filesystem::path file = stl.parent_path() / "solids.json";
  if (!std::filesystem::is_regular_file(file, ec)) return nullptr;
  try {
    const SolidsFile solids = load_solids(file);
    const SolidsFileTip* solid = find_solid_by_stl(solids, stl.filename().string());
    const InputRecord* design_input = find_input(solids.inputs, "design");
    if (solid == nullptr || design_input == nullptr) return nullptr;
    std::filesystem::path design_path = design_input->path;
    if (design_path.is_relative()) design_path = stl.parent_path() / design_path;
    if (!std::filesystem::is_regular_file(design_path, ec) || file_content_hash(design_path) != design_input->hash) {
      return nullptr;
    }
    const Design design = load_design(design_path);
    for (const DesignedTip& t : design.tips) {
      if (t.name != solid->name || !t.support) continue;
      log_info("tip " + tip + ": support (where its members touched the pad) from " + design_path.string());
      return std::make_shared<const PadSupport>(*t.support);
    }
  } catch (const InvalidInput& e) {
    log_warning(file.string() + ": the support of " + stl.string() + " not taken from the design (" + e.what() + ")");
  }
  return nullptr;
}

/// The pad size: the mount's, or `--pad` when given.
PadSize check_pad_size(const CheckCommandOptions& options, const MountTemplate& mount) {
  if (options.pad.empty()) return PadSize{mount.pad.width_mm, mount.pad.length_mm};
  if (options.pad.size() != 2 || !(options.pad[0] > 0) || !(options.pad[1] > 0)) {
    throw InvalidInput("--pad: expected the pad's width and length in mm, e.g. 15,20");
  }
  return PadSize{options.pad[0], options.pad[1]};
}

/// Tip `k` read from its STL, with the support its design recorded when the pad sizes agree; warns
/// when its pad may have been shifted by the solid stage by an amount the STL cannot tell.
PlanTip load_check_tip(const CheckCommandOptions& options, std::size_t k, const std::vector<PlanTip>& earlier,
                       const MountTemplate& mount, const PadSize& pad) {
  const std::filesystem::path path = options.tips[k];
  const MeshLoadResult loaded = load_mesh(path, parse_length_unit(options.tip_unit, "--tip-unit"));
  std::string name = path.stem().string();
  if (name.rfind("tip_", 0) == 0 && name.size() > 4) name = name.substr(4);
  if (k == 1 && name == earlier.front().name) name += "'";
  const std::string offset = options.pad_offset.empty() ? std::string("auto") : options.pad_offset[k];
  const StlPadReference reference = parse_reference(offset, name, path);
  PlanTip tip =
      plan_tip_from_stl(name, path.string(), loaded.mesh, mount, pad, options.depth, reference, options.verify.tip);
  if (auto support = recorded_support(path, name)) {
    const PadSize& p = support->pad();
    if (std::abs(p.width_mm - pad.width_mm) < 1e-9 && std::abs(p.length_mm - pad.length_mm) < 1e-9) {
      tip.support = std::move(support);
    }
  }
  const double lowest_above_front = tip.min_height() - tip.body_front_z_mm;
  if (pad_offset_word(offset) == PadOffsetWord::automatic && reference.offset_mm == 0 &&
      std::abs(lowest_above_front - mount.pad.min_height_mm) < 0.02) {
    log_warning("tip " + name + " (" + path.string() + "): the pad's lowest point is " +
                std::to_string(lowest_above_front) +
                " mm above the body, the mount's minimum: the solid stage may have shifted it outward; give "
                "--pad-offset with the shift 'tipforge solid' reported (solids.json beside the STL records it)");
  }
  return tip;
}

/// The tips' STL files and each folder's solids.json, hashed, for plan.json's inputs.
std::vector<InputRecord> check_inputs(const std::vector<std::string>& tips) {
  std::vector<InputRecord> inputs;
  inputs.reserve(tips.size() + 1);
  for (const std::string& tip : tips) inputs.push_back({"tip", tip, file_content_hash(tip)});
  std::error_code ec;
  for (const std::string& tip : tips) {
    const std::filesystem::path solids = std::filesystem::path(tip).parent_path() / "solids.json";
    if (std::filesystem::is_regular_file(solids, ec) && find_input(inputs, "solids") == nullptr) {
      inputs.push_back({"solids", solids.string(), file_content_hash(solids)});
    }
  }
  return inputs;
}

int run_check(const CheckCommandOptions& options, const Context& context) {
  if (options.tips.empty() || options.tips.size() > 2) {
    throw InvalidInput("--tip: expected one or two tip STL files (finger 1, finger 2), got " +
                       std::to_string(options.tips.size()));
  }
  if (!options.pad_offset.empty() && options.pad_offset.size() != options.tips.size()) {
    throw InvalidInput("--pad-offset: expected one value per --tip (" + std::to_string(options.tips.size()) +
                       "), got " + std::to_string(options.pad_offset.size()));
  }
  const GripperSetup gripper = gripper_setup(options.verify, context);
  const std::string mount_name = options.verify.mount.empty() ? gripper.model.mount : options.verify.mount;
  const MountTemplate mount =
      load_mount_template(resolve_template(mount_name, TemplateKind::mount, "--mount", context));
  const PadSize pad = check_pad_size(options, mount);
  if (!(options.depth > 0)) throw InvalidInput("--depth: expected a positive contact depth in mm");
  std::vector<PlanTip> tips;
  tips.reserve(options.tips.size());
  for (std::size_t k = 0; k < options.tips.size(); ++k) tips.push_back(load_check_tip(options, k, tips, mount, pad));
  std::vector<VerifyPair> pairs{VerifyPair{0, tips.size() > 1 ? 1U : 0U}};
  const PlanTip flat = flat_plan_tip(pad, options.depth, mount, options.verify.tip);
  return run_verify(options.verify, tips, pairs, flat, gripper, VerifyCommand::check, "", "",
                    check_inputs(options.tips));
}

}  // namespace

void add_check_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<CheckCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "check", "Plan grasps for printed tips read from STL (tip frame of the mount), against flat tips");
  command->add_option("--tip", options->tips, "Tip STL for finger 1, then finger 2 (one: the same tip on both)")
      ->required()
      ->type_name("STL");
  command->add_option("--tip-unit", options->tip_unit, "Unit of the tip STLs (default mm; Rethink's stock tips: m)");
  command
      ->add_option("--pad-offset", options->pad_offset,
                   "Per tip: height of its contact reference above the mount's fingertip frame, mm (the pad "
                   "shift 'tipforge solid' reported), 'centre' for the pad's centre, or 'auto' (default: the "
                   "shift solids.json beside the STL records, else 0)")
      ->delimiter(',')
      ->type_name("MM|centre|auto");
  command->add_option("--pad", options->pad, "Pad width,length in mm (default: the mount template's)")
      ->delimiter(',')
      ->type_name("W,L");
  command->add_option("--depth", options->depth, "Contact cuboid depth h, mm (default 10)");
  add_verify_options(command, options->verify);
  command->callback(
      [&context, options] { context.action = [&context, options] { return run_check(*options, context); }; });
}

}  // namespace tipforge::cli
