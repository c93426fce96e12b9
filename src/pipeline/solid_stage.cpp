#include "tipforge/pipeline/solid_stage.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/content_hash.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/output_folder.hpp"
#include "tipforge/io/template_file.hpp"
#include "tipforge/solid/mount.hpp"
#include "tipforge/stage_files/provenance.hpp"
#include "tipforge/stage_files/solids_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <system_error>

namespace tipforge {
namespace {

// The printed pad of `tip` (stage_files' printed_pad): the fitted surface within the members' height
// range on their support, falling off to the deepest measured level elsewhere (docs/design-notes.md,
// "Support and printed pad"); a design without a stored support is printed with the slab clamp.
PadSurface printed_surface(const DesignedTip& tip, const Design& design) {
  PadSurface surface;
  surface.height = printed_pad(tip, design).height_function();
  surface.width_mm = design.pad.width_mm;
  surface.length_mm = design.pad.length_mm;
  return surface;
}

SolidResult build_tip(const DesignedTip& tip, const Design& design, const MountTemplate& mount,
                      const SolidOptions& options) {
  log_info("building solid of tip " + tip.name);
  SolidResult solid;
  try {
    const PrintedPad pad = printed_pad(tip, design);
    SolidOptions with_support = options;
    // Only a stored support says where the pad is data; without one every node counts (the slab clamp).
    if (tip.support) with_support.supported = [pad](double x, double y) { return pad.support.contains(x, y); };
    solid = build_fingertip_solid(printed_surface(tip, design), mount, with_support);
  } catch (const SolverError& e) {
    throw SolverError("tip " + tip.name + ": " + e.what());
  } catch (const InvalidInput& e) {
    throw InvalidInput("tip " + tip.name + ": " + e.what());
  }
  if (solid.pad_shift_mm > 0) {
    log_warning("tip " + tip.name + ": pad surface shifted " + std::to_string(solid.pad_shift_mm) +
                " mm outward to keep the minimum wall over the slot");
  }
  return solid;
}

// DIR/solids.json: what was built and how it validated, so the design review report
// (docs/report.md) shows these numbers from a file instead of recomputing them.
SolidsFile solids_record(const SolidStageResult& result, const Design& design) {
  SolidsFile file;
  file.tipforge_version = version();
  file.mount = result.mount_file.string();
  file.job_hash = design.job_hash;
  std::error_code ec;
  if (!design.path.empty() && std::filesystem::is_regular_file(design.path, ec)) {
    file.inputs.push_back({"design", "design.json", file_content_hash(design.path)});
  }
  file.inputs.push_back({"mount", result.mount_file.string(), file_content_hash(result.mount_file)});
  for (const SolidStageTip& tip : result.tips) {
    file.tips.push_back(solids_file_tip(tip.name, tip.solid, tip.stl.filename().string(),
                                        tip.three_mf.empty() ? "" : tip.three_mf.filename().string(), tip.relief_mm));
    file.tips.back().stl_hash = file_content_hash(tip.stl);
    if (!tip.three_mf.empty()) file.tips.back().three_mf_hash = file_content_hash(tip.three_mf);
  }
  return file;
}

}  // namespace

std::filesystem::path resolve_mount_template(const std::string& mount, const std::filesystem::path& templates_dir) {
  return resolve_template_file(mount, templates_dir, TemplateKind::mount, "solid.mount");
}

namespace {

/// Tip names become file names (tip_<name>.stl, next to the baseline's tip_flat.stl) and the pad
/// becomes geometry: refuse what would escape the folder, overwrite another tip or be no solid.
void check_tips_for_solids(const std::string& file, const Design& design) {
  if (design.tips.empty()) throw InvalidInput(file + ": tips: expected at least one tip, got none");
  if (!(design.pad.width_mm > 0 && design.pad.length_mm > 0 && design.depth_mm > 0)) {
    throw InvalidInput(file + ": pad: expected w, l and h > 0 mm, got " + std::to_string(design.pad.width_mm) + ", " +
                       std::to_string(design.pad.length_mm) + " and " + std::to_string(design.depth_mm));
  }
  std::set<std::string> names;
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    const std::string where = file + ": tips[" + std::to_string(t) + "].name";
    check_file_name_part(design.tips[t].name, where, {"flat"});
    if (!names.insert(design.tips[t].name).second) {
      throw InvalidInput(where + ": '" + design.tips[t].name + "' names another tip too (expected unique names)");
    }
  }
}

std::string orientation_name(PrintOrientation orientation) {
  return orientation == PrintOrientation::pad_up ? "pad_up" : "on_side";
}

/// DIR/plate.json: the parts, where they lie, their unsupported area, and the slicer's figures.
void write_plate_json(const PlateStageResult& r, const std::filesystem::path& path) {
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  for (const PlatePart& part : r.plate.parts) {
    parts.push_back({{"name", part.name},
                     {"min_mm", {part.box.min().x(), part.box.min().y(), part.box.min().z()}},
                     {"max_mm", {part.box.max().x(), part.box.max().y(), part.box.max().z()}},
                     {"overhang_area_mm2", part.overhang_area_mm2}});
  }
  nlohmann::ordered_json doc{{"schema", "tipforge.plate/1"},
                             {"tipforge_version", version()},
                             {"file", r.plate.file.filename().string()},
                             {"unit", "millimeter"},
                             {"orientation", orientation_name(r.plate.orientation)},
                             {"footprint_mm", {r.plate.footprint_mm.x(), r.plate.footprint_mm.y()}},
                             {"parts", parts}};
  if (r.gcode) {
    doc["gcode"] = {{"file", r.gcode->file.filename().string()},
                    {"print_time_s", r.gcode->print_time_s},
                    {"filament_mm", r.gcode->filament_mm},
                    {"filament_g", r.gcode->filament_g ? nlohmann::ordered_json(*r.gcode->filament_g) : nullptr},
                    {"slice_s", r.gcode->slice_seconds}};
  } else {
    doc["gcode"] = nullptr;
    doc["gcode_message"] = r.gcode_message;
  }
  write_text_file_atomically(path, doc.dump(2) + "\n");
}

/// plate.3mf (and plate.gcode when asked and prusa-slicer is there) of the written tips.
PlateStageResult write_print_plate(const SolidStageResult& solids, const std::filesystem::path& out_dir,
                                   const SolidStageOptions& options) {
  std::vector<PlateTip> tips;
  for (const SolidStageTip& tip : solids.tips) tips.push_back(PlateTip{tip.name, tip.solid.mesh});
  PlateStageResult r;
  r.plate = write_plate(tips, out_dir / "plate.3mf", options.print.layout);
  if (options.print.gcode) {
    const std::filesystem::path profile = resolve_print_profile(options.print, options.templates_dir);
    const std::filesystem::path slicer = find_prusa_slicer();
    if (slicer.empty()) {
      r.gcode_message =
          "prusa-slicer is not installed (Debian: apt-get install prusa-slicer), so plate.3mf was not "
          "sliced; slice it with the profile " +
          profile.string();
      log_warning(r.gcode_message);
    } else {
      log_info("slicing plate.3mf with " + slicer.string());
      r.gcode = slice_plate(slicer, r.plate.file, profile, out_dir / "plate.gcode");
    }
  }
  r.json = out_dir / "plate.json";
  write_plate_json(r, r.json);
  return r;
}

SolidStageResult build_and_write_solids(const Design& design, const std::string& where,
                                        const std::filesystem::path& out_dir, const SolidStageOptions& options) {
  check_tips_for_solids(where, design);
  if (options.print.gcode)
    (void)resolve_print_profile(options.print, options.templates_dir);  // before the solids are built
  SolidStageResult result;
  result.mount_file = resolve_mount_template(options.mount, options.templates_dir);
  const MountTemplate mount = load_mount_template(result.mount_file, options.mount_overrides);
  std::vector<DesignedTip> tips = design.tips;
  tips.push_back(find_tip(design, "flat"));
  for (const DesignedTip& tip : tips) {
    SolidStageTip out;
    out.name = tip.name;
    out.solid = build_tip(tip, design, mount, options.solid);
    if (tip.support) out.relief_mm = tip.support->high_mm() - tip.support->low_mm();
    out.stl = out_dir / ("tip_" + tip.name + ".stl");
    if (options.write_3mf) out.three_mf = out_dir / ("tip_" + tip.name + ".3mf");
    result.tips.push_back(std::move(out));
  }
  // Only once every solid is valid: a failed tip never leaves a partial set of files.
  // Files in the maker's link frame (identity for Baxter), so they drop into the description package.
  for (SolidStageTip& tip : result.tips) {
    const TriangleMesh in_link = mesh_in_link_frame(mount, tip.solid.mesh);
    write_stl(tip.stl, in_link);
    if (!tip.three_mf.empty()) write_3mf(tip.three_mf, in_link);
    if (options.write_urdf) {
      const UrdfFiles urdf =
          write_tip_urdf(out_dir / "urdf", tip.name, tip.stl.filename().string(), in_link, mount.name, options.urdf);
      tip.urdf = urdf.urdf;
      tip.xacro = urdf.xacro;
      tip.mass = urdf.mass;
    }
  }
  write_solids(out_dir / "solids.json", solids_record(result, design));
  if (options.print.plate || options.print.gcode) result.plate = write_print_plate(result, out_dir, options);
  return result;
}

}  // namespace

std::filesystem::path resolve_print_profile(const PlateStageOptions& options,
                                            const std::filesystem::path& templates_dir) {
  std::filesystem::path profile =
      options.profile.empty() ? templates_dir / "print" / "tpu95a_prusaslicer.ini" : options.profile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(profile, ec)) {
    throw InvalidInput("print profile " + profile.string() + " not found (expected a PrusaSlicer .ini)");
  }
  return profile;
}

SolidStageResult run_solid_stage(const Design& design, const std::filesystem::path& out_dir,
                                 const SolidStageOptions& options) {
  return build_and_write_solids(design, "design", out_dir, options);
}

SolidStageResult run_solid_stage(const std::filesystem::path& design_path, const std::filesystem::path& out_dir,
                                 const SolidStageOptions& options) {
  const Design design = load_design(design_path);
  // A design.json made from another clusters.json than the one beside it: a mixed folder.
  const std::filesystem::path clusters = design_path.parent_path() / "clusters.json";
  std::error_code ec;
  if (std::filesystem::is_regular_file(clusters, ec))
    check_input_hash(design_path.string(), design.inputs, "clusters", clusters);
  return build_and_write_solids(design, design_path.string(), out_dir, options);
}

}  // namespace tipforge
