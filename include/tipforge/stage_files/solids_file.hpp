#pragma once
/// \file
/// solids.json (schema `tipforge.solids/1`): what the solid stage built and how each solid
/// validated, read by the report and `tipforge check`. The one reader and the one writer of the
/// file; the fields are documented in docs/file-formats.md.

#include "tipforge/core/content_hash.hpp"
#include "tipforge/solid/solid.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// The `schema` value of solids.json.
inline constexpr const char* solids_schema = "tipforge.solids/1";

/// One written solid.
struct SolidsFileTip {
  std::string name;                         ///< I, II, … or flat
  std::string stl;                          ///< STL file name, relative to the folder
  std::string three_mf;                     ///< 3MF file name, or empty when none was written
  std::string stl_hash;                     ///< content hash of the STL as written
  std::string three_mf_hash;                ///< content hash of the 3MF as written, empty when none
  double volume_mm3 = 0;                    ///< volume of the mesh
  double expected_volume_mm3 = 0;           ///< independent estimate (SolidResult)
  std::size_t triangles = 0;                ///< face count
  bool valid = false;                       ///< all checks passed
  std::vector<ValidationCheck> validation;  ///< every check, in order
  double pad_shift_mm = 0;                  ///< how far the pad surface was moved along +Z^F
  double min_wall_over_slot_mm = 0;         ///< thinnest material over the slot
  double max_pad_height_mm = 0;             ///< highest pad point above the body's front face
  double floor_y_mm = 0;                    ///< y in T of the pad block's floor
  double thickness_mm = 0;                  ///< the body's back face to the pad's top (0 in files before issue 13)
  /// The height range the tip's members measured (design.json's support high − low), mm: the relief
  /// the pad needs; 0 for the flat tip and designs without a support.
  double relief_mm = 0;
  bool sunk = false;           ///< the pad sinks into the body where the slot leaves room (false before)
  double lifted_fraction = 0;  ///< share of the print grid's nodes raised to the wall (0 before)
  std::size_t grid_x = 0;      ///< pad grid cells along X^F
  std::size_t grid_y = 0;      ///< pad grid cells along Y^F
};

/// A whole solids.json.
struct SolidsFile {
  std::filesystem::path path;    ///< the file read, or empty
  std::string tipforge_version;  ///< version that wrote it
  std::string mount;             ///< the mount template file used
  std::string job_hash;          ///< the job's hash, as design.json records it
  /// What the solids were made from: design.json ("design") and the mount template ("mount"), hashed.
  std::vector<InputRecord> inputs;
  std::string frame = "mount template tip frame T, mm";  ///< frame and unit of the STL files
  std::vector<SolidsFileTip> tips;                       ///< designed tips in design order, then flat
};

/// The record of one solid written as `stl` (and `three_mf`, empty when not written).
[[nodiscard]] SolidsFileTip solids_file_tip(const std::string& name, const SolidResult& solid, const std::string& stl,
                                            const std::string& three_mf, double relief_mm = 0);

/// Reads solids.json.
/// \throws IoError when the file cannot be read; InvalidInput naming the file and field when it is
///         not valid JSON, not a tipforge.solids/1 document, or a field is missing or of the wrong type
[[nodiscard]] SolidsFile load_solids(const std::filesystem::path& path);

/// Writes `solids` to `path` atomically (pretty-printed, keys sorted).
/// \throws IoError when the file cannot be written
void write_solids(const std::filesystem::path& path, const SolidsFile& solids);

/// The tip of `solids` whose STL file is named `stl_name`, or nullptr.
[[nodiscard]] const SolidsFileTip* find_solid_by_stl(const SolidsFile& solids, const std::string& stl_name);

}  // namespace tipforge
