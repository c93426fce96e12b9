#pragma once
/// \file
/// The design review report (`tipforge report DIR`, docs/report.md): one offline HTML page,
/// DIR/report/index.html, with its pictures in DIR/report/img/. It reads the stage files only
/// (clusters.json, areas/*.ply, design.json, residuals/residuals.json, solids.json, tip_*.stl and,
/// when a verification ran, plan.json), never the stages' result structs, so it can be rebuilt at
/// any time from a design folder. Every number on the page carries a `data-src` attribute naming
/// the JSON file (relative to DIR) and the JSON pointer it was printed from, e.g.
/// `<span data-src="design.json#/tips/0/residual/2/rms_mm">0.418</span>`.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// Options of write_report().
struct ReportOptions {
  /// templates/ folder holding report/page.html and report/style.css; empty: find_templates_dir()
  /// without an override (the installed share/tipforge/templates or the source tree's templates/).
  std::filesystem::path templates_dir;
  /// Verification results (`tipforge plan` output files); empty: DIR/plan.json when it exists.
  std::vector<std::filesystem::path> plan_files;
  /// Test aid: an inline script marks every <img> with data-loaded="yes|no" once the page has
  /// loaded and records script errors on <body>, so a headless browser's DOM dump shows them.
  bool image_check_script = false;
  double pixels_per_mm = 8;  ///< raster scale of the contact-area, surface and residual maps
  int view_size_px = 300;    ///< size of each square panel of the mesh views, pixels
};

/// What write_report() wrote.
struct ReportResult {
  std::filesystem::path index_html;           ///< DIR/report/index.html
  std::vector<std::filesystem::path> images;  ///< every picture the page shows, in DIR/report/img/
  std::size_t numbers = 0;                    ///< numbers printed with a data-src attribute
  std::vector<std::string> sections;          ///< ids of the page's sections, in order
  std::vector<std::string> notes;             ///< what the page says is missing (e.g. no verification run)
};

/// Writes the design review page of the design folder `dir`: the job (objects, grasps, fingertip
/// size, settings); the W(K) elbow plot with the chosen K; each primitive's member contact areas as
/// height maps (paper Fig. 6); each fitted surface as a height map with its residual maps against
/// every member and against the flat tip on one shared scale in mm (Fig. 7); each solid from three
/// views with volume, triangles and validation (Fig. 8); and the verification (planned grasps on
/// the objects, residuals designed vs flat, contact fractions, penetration; Fig. 10–11) when plan
/// files exist. Sections whose input files are missing say so instead. All files are written
/// atomically; pictures the page no longer shows are removed from DIR/report/img/.
/// \pre dir holds at least clusters.json (from `tipforge cluster` or `tipforge design`)
/// \throws IoError when a file cannot be read or written; InvalidInput when a JSON file is not
///         valid JSON or lacks a field the page needs (the message names the file and the JSON
///         pointer), or when the template lacks a placeholder
ReportResult write_report(const std::filesystem::path& dir, const ReportOptions& options = {});

}  // namespace tipforge
