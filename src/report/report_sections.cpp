// Sections of the design review page built from the design stages' files: the job, the elbow,
// the primitives (paper Fig. 6), the surfaces and residual maps (Fig. 7) and the solids (Fig. 8).

#include "report_internal.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/point_cloud_io.hpp"
#include "tipforge/report/plots.hpp"
#include "tipforge/report/render.hpp"
#include "tipforge/stage_files/design_file.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <system_error>

namespace tipforge::report_detail {
namespace {

const Ptr root{};

/// A file name safe for img/: letters, digits, '-', '_' and '.'; anything else becomes '_'.
std::string safe_name(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out.empty() ? std::string("_") : out;
}

/// Generic "key: value" rows for the scalar members of an object (settings blocks).
std::string settings_rows(Page& page, const JsonFile& file, const Ptr& ptr) {
  std::string html;
  const nlohmann::json& object = file.at(ptr);
  if (!object.is_object()) return html;
  for (const auto& item : object.items()) {
    const Ptr p = ptr / item.key();
    std::string value;
    if (item.value().is_number_integer() || item.value().is_number_unsigned()) {
      value = page.integer(file, p);
    } else if (item.value().is_number()) {
      value = page.general(file, p);
    } else if (item.value().is_string()) {
      value = page.text(file, p);
    } else if (item.value().is_boolean()) {
      value = page.flag(file, p);
    } else {
      continue;
    }
    html += "<dt><code>" + escape_html(item.key()) + "</code></dt><dd>" + value + "</dd>";
  }
  return html;
}

/// Index of every area id of clusters.json.
std::map<std::string, std::size_t> area_indices(const JsonFile& clusters) {
  std::map<std::string, std::size_t> index;
  const std::size_t n = clusters.size(root / "areas");
  for (std::size_t i = 0; i < n; ++i) index[clusters.string(root / "areas" / i / "id")] = i;
  return index;
}

std::size_t find_area(const std::map<std::string, std::size_t>& index, const std::string& id, const JsonFile& file,
                      const Ptr& ptr) {
  const auto it = index.find(id);
  if (it == index.end()) {
    throw InvalidInput(file.path.string() + ": " + ptr.text + ": area '" + id + "' is not an area of clusters.json");
  }
  return it->second;
}

/// The residuals.json map of `area` against tip `tip`, or npos.
std::size_t find_map(const JsonFile& residuals, const std::string& tip, const std::string& area) {
  const std::size_t n = residuals.size(root / "maps");
  for (std::size_t i = 0; i < n; ++i) {
    const Ptr m = root / "maps" / i;
    if (residuals.string(m / "area") == area && residuals.string(m / "tip") == tip) return i;
  }
  return std::string::npos;
}

}  // namespace

std::string summary_section(Page& page, const JsonFile& clusters, const JsonFile* design, const JsonFile* solids) {
  std::string html;
  // The number of areas as the file states it: the one class of K = 1.
  const Ptr one_class = root / "per_k" / 0;
  std::string areas;
  if (clusters.has(one_class / "K") && clusters.number(one_class / "K") == 1 &&
      clusters.has(one_class / "class_sizes" / 0)) {
    areas = " from " + page.integer(clusters, one_class / "class_sizes" / 0) + " contact areas";
  }
  html += "<p>" + page.integer(clusters, root / "K") + " contact primitives chosen by " +
          page.text(clusters, root / "K_source") + areas +
          "; clustering proven optimal: " + page.flag(clusters, root / "optimal") + ".</p>\n";
  if (design == nullptr) return html;
  // Solids by tip name.
  std::map<std::string, std::size_t> solid_of;
  if (solids != nullptr) {
    const std::size_t n = solids->size(root / "tips");
    for (std::size_t i = 0; i < n; ++i) solid_of[solids->string(root / "tips" / i / "name")] = i;
  }
  html += "<table><tr><th>tip</th><th>members</th><th class=\"n\">objective " + ref("(eq. 10)") +
          "</th><th class=\"n\">flat tip's objective</th><th class=\"n\">volume, mm³</th><th>valid solid</th>"
          "<th>file</th></tr>\n";
  const auto solid_cells = [&](const std::string& name) {
    const auto it = solid_of.find(name);
    if (solids == nullptr || it == solid_of.end()) return std::string("<td></td><td></td><td></td>");
    const Ptr t = root / "tips" / it->second;
    return "<td class=\"n\">" + page.fixed(*solids, t / "volume_mm3", 1) + "</td><td>" +
           page.flag(*solids, t / "valid", "yes", "NO") + "</td><td>" + page.code(*solids, t / "stl") + "</td>";
  };
  const std::size_t n_tips = design->size(root / "tips");
  for (std::size_t t = 0; t < n_tips; ++t) {
    const Ptr tip = root / "tips" / t;
    std::string members;
    const std::size_t n = design->size(tip / "members");
    for (std::size_t m = 0; m < n; ++m) {
      members +=
          (m == 0 ? "" : ", ") + page.code(*design, tip / "members" / m) + " " + page.text(*design, tip / "labels" / m);
    }
    html += "<tr><td>" + page.text(*design, tip / "name") + "</td><td>" + members + "</td><td class=\"n\">" +
            page.general(*design, tip / "objective" / "final", 5) + "</td><td class=\"n\">" +
            page.general(*design, tip / "objective" / "flat", 5) + "</td>" + solid_cells(design->string(tip / "name")) +
            "</tr>\n";
  }
  if (design->has(root / "flat" / "name")) {
    html += "<tr><td>" + page.text(*design, root / "flat" / "name") + "</td><td>baseline</td><td></td><td></td>" +
            solid_cells(design->string(root / "flat" / "name")) + "</tr>\n";
  }
  html += "</table>\n";
  return html;
}

std::string job_section(Page& page, const JsonFile& clusters, const JsonFile* design) {
  std::string html;
  html +=
      "<p>The training objects and their example grasps, the fingertip pad the contact areas are "
      "cut with " +
      ref("(eq. 1–2)") + ", and the settings of the run.</p>\n";

  html +=
      "<h3>Objects and example grasps</h3>\n<table><tr><th>object</th><th>label</th><th>grasp</th>"
      "<th>" +
      math("c<sub>1</sub>") + ", mm</th><th>" + math("c<sub>2</sub>") +
      ", mm</th><th>finger direction t</th>"
      "<th class=\"n\">width, mm</th><th>source</th></tr>\n";
  const std::size_t n_grasps = clusters.size(root / "grasps");
  for (std::size_t g = 0; g < n_grasps; ++g) {
    const Ptr p = root / "grasps" / g;
    html += "<tr><td>" + page.code(clusters, p / "object") + "</td><td>" + page.text(clusters, p / "label") +
            "</td><td class=\"n\">" + page.integer(clusters, p / "grasp") + "</td><td>" +
            page.vector3(clusters, p / "c1") + "</td><td>" + page.vector3(clusters, p / "c2") + "</td><td>" +
            page.vector3_fixed(clusters, p / "t", 3) + "</td><td class=\"n\">" +
            page.fixed(clusters, p / "width_mm", 2) + "</td><td>" +
            page.choice(clusters, p / "automatic", "sampled", "given in the job") + "</td></tr>\n";
  }
  html += "</table>\n";

  html += "<h3>Fingertip pad</h3>\n<dl class=\"kv\">";
  html +=
      "<dt>width w (across the finger)</dt><dd>" + page.general(clusters, root / "fingertip" / "width_mm") + " mm</dd>";
  html += "<dt>length l (along the finger)</dt><dd>" + page.general(clusters, root / "fingertip" / "length_mm") +
          " mm</dd>";
  html += "<dt>contact depth h</dt><dd>" + page.general(clusters, root / "fingertip" / "depth_mm") + " mm</dd>";
  html += "<dt>surface sampling</dt><dd>" + page.general(clusters, root / "fingertip" / "sampling_mm") + " mm</dd>";
  html += "</dl>\n";

  html += "<h3>Settings</h3>\n<dl class=\"kv\">";
  if (clusters.has(root / "job")) html += settings_rows(page, clusters, root / "job");
  html += "<dt>primitives K</dt><dd>" + page.integer(clusters, root / "K") + " (" +
          page.text(clusters, root / "K_source") + ")</dd>";
  if (clusters.has(root / "search" / "method")) {
    html += "<dt>clustering search</dt><dd>" + page.text(clusters, root / "search" / "method") + "</dd>";
  }
  if (design != nullptr && design->has(root / "fit")) html += settings_rows(page, *design, root / "fit");
  if (clusters.has(root / "tipforge_version")) {
    html += "<dt>tipforge</dt><dd>" + page.code(clusters, root / "tipforge_version") + "</dd>";
  }
  html += "</dl>\n";

  html +=
      "<h3>Contact areas</h3>\n<table><tr><th>area</th><th>object</th><th class=\"n\">grasp</th>"
      "<th class=\"n\">finger</th><th>label</th><th class=\"n\">points</th></tr>\n";
  const std::size_t n_areas = clusters.size(root / "areas");
  for (std::size_t a = 0; a < n_areas; ++a) {
    const Ptr p = root / "areas" / a;
    html += "<tr><td>" + page.code(clusters, p / "id") + "</td><td>" + page.code(clusters, p / "object") +
            "</td><td class=\"n\">" + page.integer(clusters, p / "grasp") + "</td><td class=\"n\">" +
            page.integer(clusters, p / "finger") + "</td><td>" + page.text(clusters, p / "label") +
            "</td><td class=\"n\">" + page.integer(clusters, p / "points") + "</td></tr>\n";
  }
  html += "</table>\n";
  return html;
}

std::string elbow_section(Page& page, const JsonFile& clusters) {
  std::string html;
  const std::size_t n = clusters.size(root / "W");
  std::vector<double> w;
  for (std::size_t k = 0; k < n; ++k) w.push_back(clusters.number(root / "W" / k));
  const int chosen = static_cast<int>(clusters.number(root / "K"));
  html += "<p>W(K), the mean in-class pairwise difference " + ref("(eq. 3–4)") +
          " of the exact clustering with K classes; K is where the curve is farthest from the chord between "
          "its end points. Chosen: K = " +
          page.integer(clusters, root / "K") + " (" + page.text(clusters, root / "K_source") + ").</p>\n";
  if (!w.empty() && chosen >= 1 && chosen <= static_cast<int>(w.size())) {
    const std::filesystem::path file = page.img_dir / "elbow.svg";
    write_elbow_plot(file, w, chosen);
    html += "<div class=\"gallery\">" +
            page.image(file, "W(K) elbow plot",
                       "W(K) against K, the chosen K circled (drawn from <code>clusters.json</code>).") +
            "</div>\n";
  } else {
    html += note("The chosen K is outside the W(K) curve of clusters.json; no plot.");
  }
  if (!clusters.has(root / "per_k")) return html;
  html +=
      "<table><tr><th class=\"n\">K</th><th class=\"n\">W(K), mm²</th><th class=\"n\">objective ΣΓ, mm²</th>"
      "<th class=\"n\">lower bound</th><th>proven optimal</th><th class=\"n\">nodes expanded</th>"
      "<th>class sizes</th><th class=\"n\">elbow distance</th><th class=\"n\">time, s</th></tr>\n";
  const std::size_t rows = clusters.size(root / "per_k");
  const bool has_distance = clusters.has(root / "elbow" / "distance");
  for (std::size_t r = 0; r < rows; ++r) {
    const Ptr p = root / "per_k" / r;
    std::string sizes;
    const std::size_t n_sizes = clusters.size(p / "class_sizes");
    for (std::size_t s = 0; s < n_sizes; ++s) {
      sizes += (s == 0 ? "" : ", ") + page.integer(clusters, p / "class_sizes" / s);
    }
    const bool is_chosen = static_cast<int>(clusters.number(p / "K")) == chosen;
    html += std::string(is_chosen ? "<tr style=\"font-weight:600\">" : "<tr>") + "<td class=\"n\">" +
            page.integer(clusters, p / "K") + "</td><td class=\"n\">" + page.fixed(clusters, p / "W", 4) +
            "</td><td class=\"n\">" + page.fixed(clusters, p / "objective", 3) + "</td><td class=\"n\">" +
            page.fixed(clusters, p / "lower_bound", 3) + "</td><td>" + page.flag(clusters, p / "optimal") +
            "</td><td class=\"n\">" + page.integer(clusters, p / "nodes_expanded") + "</td><td>" + sizes +
            "</td><td class=\"n\">" +
            (has_distance && r < clusters.size(root / "elbow" / "distance")
                 ? page.fixed(clusters, root / "elbow" / "distance" / r, 3)
                 : std::string()) +
            "</td><td class=\"n\">" + page.general(clusters, p / "time_s", 3) + "</td></tr>\n";
  }
  html += "</table>\n";
  return html;
}

namespace {

/// Index into design.json's tips of each primitive (class) that has a tip.
std::map<int, std::size_t> tip_of_primitive(const JsonFile* design) {
  std::map<int, std::size_t> tip_index;
  if (design == nullptr) return tip_index;
  const std::size_t n_tips = design->size(root / "tips");
  for (std::size_t t = 0; t < n_tips; ++t) {
    if (design->has(root / "tips" / t / "primitive")) {
      tip_index[static_cast<int>(design->number(root / "tips" / t / "primitive"))] = t;
    }
  }
  return tip_index;
}

// One contact area as a height map with its caption (or the caption and a note when its PLY is missing).
std::string contact_area_figure(Page& page, const JsonFile& clusters, std::size_t a, HeightMapOptions& options) {
  const Ptr p = root / "areas" / a;
  const std::string id = clusters.string(p / "id");
  const std::filesystem::path ply = page.dir / clusters.string(p / "file");
  std::error_code ec;
  const std::string caption = page.code(clusters, p / "id") + " " + page.text(clusters, p / "label") + ", " +
                              page.code(clusters, p / "object") + " grasp " + page.integer(clusters, p / "grasp") +
                              ", finger " + page.integer(clusters, p / "finger") + ", " +
                              page.integer(clusters, p / "points") + " points";
  if (!std::filesystem::is_regular_file(ply, ec)) {
    page.notes.push_back("missing contact area " + ply.string());
    return "<figure><figcaption>" + caption + "<br>(missing " + escape_html(ply.string()) + ")</figcaption></figure>";
  }
  const PointCloud cloud = load_point_cloud(ply);
  const std::filesystem::path file = page.img_dir / ("contact_" + safe_name(id) + ".png");
  options.title = id + " (" + clusters.string(p / "label") + ")";
  write_points_height_map_png(file, cloud.points, options);
  return page.image(file, "contact area " + id, caption);
}

}  // namespace

std::string primitives_section(Page& page, const JsonFile& clusters, const JsonFile* design) {
  std::string html;
  const double h = clusters.number(root / "fingertip" / "depth_mm");
  html += "<p>Each primitive with its member contact areas " + ref("(Fig. 6)") +
          ": the object's surface points inside the pad's cuboid, in the fingertip frame F, seen from the pad "
          "(x to the right, y, the finger direction, up) and coloured by their height z over the pad on one "
          "scale from " +
          math("−h/2") + " to " + math("h/2") + " (h = " + page.general(clusters, root / "fingertip" / "depth_mm") +
          " mm).</p>\n";
  const std::size_t n_areas = clusters.size(root / "areas");
  if (clusters.size(root / "assignment") != n_areas) {
    throw InvalidInput(clusters.path.string() + ": /assignment: expected one class per area (" +
                       std::to_string(n_areas) + ")");
  }
  const int k = static_cast<int>(clusters.number(root / "K"));
  const std::map<int, std::size_t> tip_index = tip_of_primitive(design);
  HeightMapOptions options;
  options.pad_width_mm = clusters.number(root / "fingertip" / "width_mm");
  options.pad_length_mm = clusters.number(root / "fingertip" / "length_mm");
  options.z_min_mm = -h / 2;
  options.z_max_mm = h / 2;
  options.pixels_per_mm = page.options.pixels_per_mm;
  // Discs about as wide as the sampling spacing, so the area reads as a surface.
  options.dot_radius_mm = std::clamp(0.6 * clusters.number(root / "fingertip" / "sampling_mm"), 0.1, 2.0);
  const auto class_of = [&](std::size_t a) { return static_cast<int>(clusters.number(root / "assignment" / a)); };
  for (int c = 0; c < k; ++c) {
    // The class number as stored: the assignment of its first member.
    std::size_t first = n_areas;
    for (std::size_t a = 0; a < n_areas && first == n_areas; ++a) {
      if (class_of(a) == c) first = a;
    }
    if (first == n_areas) continue;  // an empty class (never for an exact K-clustering)
    html += "<div class=\"card\">\n<h3>Class " + page.integer(clusters, root / "assignment" / first);
    if (const auto it = tip_index.find(c); it != tip_index.end()) {
      html += " → tip " + page.text(*design, root / "tips" / it->second / "name");
    }
    html += "</h3>\n<div class=\"gallery\">";
    for (std::size_t a = 0; a < n_areas; ++a) {
      if (class_of(a) == c) html += contact_area_figure(page, clusters, a, options);
    }
    html += "</div>\n</div>\n";
  }
  return html;
}

namespace {

/// "area_00 corner, area_01 corner" of a tip's members, each printed from design.json.
std::string member_list(Page& page, const JsonFile& design, const Ptr& tip) {
  std::string members;
  const std::size_t n_members = design.size(tip / "members");
  for (std::size_t m = 0; m < n_members; ++m) {
    members +=
        (m == 0 ? "" : ", ") + page.code(design, tip / "members" / m) + " " + page.text(design, tip / "labels" / m);
  }
  return members;
}

// The printed pad's height map (what the solid stage prints: fit/pad_support.hpp), the fitted S on
// its support (grey where no member touched), the support's figures and the objective values.
std::string surface_panel(Page& page, const JsonFile& design, const Ptr& tip, const std::string& name,
                          const PrintedPad& pad, HeightMapOptions options) {
  const std::filesystem::path printed_file = page.img_dir / ("surface_" + safe_name(name) + ".png");
  const std::filesystem::path support_file = page.img_dir / ("support_" + safe_name(name) + ".png");
  options.title = "printed pad of tip " + name;
  write_surface_height_map_png(
      printed_file, [&pad](double x, double y) { return pad.height_at(x, y); }, options, 1.0);
  options.title = "S(x, y) on the support of tip " + name;
  write_surface_height_map_png(
      support_file,
      [&pad](double x, double y) {
        return pad.support.contains(x, y) ? pad.surface.height_at(x, y) : std::numeric_limits<double>::quiet_NaN();
      },
      options, 1.0);
  std::string html = "<div class=\"gallery\">" +
                     page.image(printed_file, "printed pad of tip " + name,
                                "Height map of the printed pad: S where the members touched, falling off to the "
                                "deepest supported level elsewhere.") +
                     page.image(support_file, "fitted surface on the support of tip " + name,
                                "S on the support (where the members have points), from the control points and the "
                                "support in <code>design.json</code>; grey: no member touched.");
  html += "<div><dl class=\"kv\">";
  if (design.has(tip / "support")) {
    html +=
        "<dt>share of the pad on the support</dt><dd>" + page.fixed(design, tip / "support" / "fraction", 3) + "</dd>";
    html += "<dt>members' height range, mm</dt><dd>" + page.fixed(design, tip / "support" / "low_mm", 2) + " … " +
            page.fixed(design, tip / "support" / "high_mm", 2) + "</dd>";
    html += "<dt>fall-off, mm</dt><dd>" + page.general(design, tip / "support" / "falloff_mm", 3) + "</dd>";
    html += "<dt>unsupported plateau (share of the pad)</dt><dd>" +
            page.fixed(design, tip / "printed_pad" / "plateau_fraction", 3) + "</dd>";
  }
  html += "<dt>objective " + ref("(eq. 10)") + " at the start</dt><dd>" +
          page.general(design, tip / "objective" / "start", 5) + "</dd>";
  html += "<dt>objective, final</dt><dd>" + page.general(design, tip / "objective" / "final", 5) + "</dd>";
  html += "<dt>objective of the flat tip</dt><dd>" + page.general(design, tip / "objective" / "flat", 5) + "</dd>";
  if (design.has(tip / "nlopt")) html += settings_rows(page, design, tip / "nlopt");
  html += "</dl></div></div>\n";
  return html;
}

// Per member: residual statistics against the tip and the flat tip, and the RMS on every tip.
std::string residual_table(Page& page, const JsonFile& design, const Ptr& tip,
                           const std::vector<std::string>& tip_names) {
  std::string html =
      "<table><tr><th>member</th><th>label</th><th class=\"n\">RMS, mm</th><th class=\"n\">mean |r|, mm</th>"
      "<th class=\"n\">max |r|, mm</th><th class=\"n\">flat RMS</th><th class=\"n\">flat mean |r|</th>"
      "<th class=\"n\">flat max |r|</th>";
  for (const std::string& other : tip_names) html += "<th class=\"n\">RMS on tip " + escape_html(other) + "</th>";
  html += "</tr>\n";
  const std::size_t n_res = design.size(tip / "residual");
  for (std::size_t r = 0; r < n_res; ++r) {
    const Ptr p = tip / "residual" / r;
    html += "<tr><td>" + page.code(design, p / "area") + "</td><td>" + page.text(design, p / "label") +
            "</td><td class=\"n\">" + page.fixed(design, p / "rms_mm", 3) + "</td><td class=\"n\">" +
            page.fixed(design, p / "mean_abs_mm", 3) + "</td><td class=\"n\">" + page.fixed(design, p / "max_mm", 3) +
            "</td><td class=\"n\">" + page.fixed(design, p / "flat" / "rms_mm", 3) + "</td><td class=\"n\">" +
            page.fixed(design, p / "flat" / "mean_abs_mm", 3) + "</td><td class=\"n\">" +
            page.fixed(design, p / "flat" / "max_mm", 3) + "</td>";
    for (const std::string& other : tip_names) {
      const Ptr q = p / "rms_mm_by_tip" / other;
      html += "<td class=\"n\">" + (design.has(q) ? page.fixed(design, q, 3) : std::string()) + "</td>";
    }
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

/// The designed and the flat residual maps of one residuals.json entry.
struct ResidualMapPair {
  HeatMap designed;
  HeatMap flat;
};

ResidualMapPair read_residual_maps(const JsonFile& residuals, const Ptr& map, const PadSize& pad) {
  const Ptr pts = map / "points_x_y_designed_flat_mm";
  const std::size_t n_points = residuals.size(pts);
  ResidualMapPair pair;
  pair.designed.pad_width_mm = pair.flat.pad_width_mm = pad.width_mm;
  pair.designed.pad_length_mm = pair.flat.pad_length_mm = pad.length_mm;
  for (std::size_t i = 0; i < n_points; ++i) {
    const nlohmann::json& row = residuals.at(pts / i);
    if (!row.is_array() || row.size() != 4 || !row[0].is_number() || !row[1].is_number() || !row[2].is_number() ||
        !row[3].is_number()) {
      throw InvalidInput(residuals.path.string() + ": " + (pts / i).text + ": expected [x, y, designed, flat] in mm");
    }
    const Eigen::Vector2d xy(row[0].get<double>(), row[1].get<double>());
    pair.designed.xy.push_back(xy);
    pair.flat.xy.push_back(xy);
    pair.designed.residual_mm.push_back(row[2].get<double>());
    pair.flat.residual_mm.push_back(row[3].get<double>());
  }
  return pair;
}

// The residual maps of one member against tip `name` and the flat tip, on the shared scale.
std::string residual_map_pair(Page& page, const JsonFile& residuals, std::size_t map, const std::string& name,
                              const std::string& area, const PadSize& pad, const HeatMapOptions& options) {
  const Ptr mp = root / "maps" / map;
  ResidualMapPair pair = read_residual_maps(residuals, mp, pad);
  pair.designed.title = "tip " + name + " vs " + area;
  pair.flat.title = "flat tip vs " + area;
  const std::filesystem::path designed_file =
      page.img_dir / ("residual_" + safe_name(name) + "_" + safe_name(area) + ".png");
  const std::filesystem::path flat_file = page.img_dir / ("residual_flat_" + safe_name(area) + ".png");
  write_heat_map_png(designed_file, pair.designed, options);
  write_heat_map_png(flat_file, pair.flat, options);
  std::string html = "<div class=\"pair\">";
  html += page.image(designed_file, "residual map of tip " + name + " against " + area,
                     "tip " + escape_html(name) + " vs " + page.code(residuals, mp / "area") + ": RMS " +
                         page.fixed(residuals, mp / "designed" / "rms_mm", 3) + " mm, max " +
                         page.fixed(residuals, mp / "designed" / "max_mm", 3) + " mm");
  html += page.image(flat_file, "residual map of the flat tip against " + area,
                     "flat tip vs " + page.code(residuals, mp / "area") + ": RMS " +
                         page.fixed(residuals, mp / "flat" / "rms_mm", 3) + " mm, max " +
                         page.fixed(residuals, mp / "flat" / "max_mm", 3) + " mm");
  return html + "</div>";
}

/// What every tip card of the surfaces section shares.
struct SurfaceContext {
  const JsonFile& clusters;
  const JsonFile& design;
  const JsonFile* residuals;
  const Design& fitted;
  std::vector<std::string> tip_names;
  HeightMapOptions surface_options;
  HeatMapOptions heat_options;
};

std::string tip_card(Page& page, const SurfaceContext& c, std::size_t t) {
  const Ptr tip = root / "tips" / t;
  const std::string& name = c.tip_names[t];
  std::string html = "<div class=\"card\">\n<h3>Tip " + page.text(c.design, tip / "name") + "</h3>\n";
  html += "<p>Members: " + member_list(page, c.design, tip) + ".</p>\n";
  html += surface_panel(page, c.design, tip, name, printed_pad(c.fitted.tips[t], c.fitted), c.surface_options);
  html += residual_table(page, c.design, tip, c.tip_names);
  if (c.residuals == nullptr) {
    html += note("No <code>residuals/residuals.json</code>: no residual maps.");
    return html + "</div>\n";
  }
  const std::map<std::string, std::size_t> areas = area_indices(c.clusters);
  html += "<div class=\"gallery\">";
  const std::size_t n_members = c.design.size(tip / "members");
  for (std::size_t m = 0; m < n_members; ++m) {
    const std::string area = c.design.string(tip / "members" / m);
    (void)find_area(areas, area, c.design, tip / "members" / m);
    const std::size_t map = find_map(*c.residuals, name, area);
    if (map == std::string::npos) {
      html +=
          note("No residual map of " + escape_html(area) + " against tip " + escape_html(name) + " in residuals.json.");
      continue;
    }
    html += residual_map_pair(page, *c.residuals, map, name, area, c.fitted.pad, c.heat_options);
  }
  return html + "</div>\n</div>\n";
}

}  // namespace

std::string surfaces_section(Page& page, const JsonFile& clusters, const JsonFile* design, const JsonFile* residuals) {
  if (design == nullptr) {
    page.notes.push_back("no design.json");
    return note(
        "No <code>design.json</code> in the folder: the surfaces are not fitted yet (run "
        "<code>tipforge fit DIR</code>).");
  }
  // The surfaces through design.json's one reader; the page's numbers from the file's pointers.
  const Design fitted = load_design(design->path);
  SurfaceContext c{clusters, *design, residuals, fitted, {}, {}, {}};
  for (const DesignedTip& tip : fitted.tips) c.tip_names.push_back(tip.name);
  const double h = fitted.depth_mm;
  c.surface_options.pad_width_mm = fitted.pad.width_mm;
  c.surface_options.pad_length_mm = fitted.pad.length_mm;
  c.surface_options.z_min_mm = -h / 2;
  c.surface_options.z_max_mm = h / 2;
  c.surface_options.pixels_per_mm = page.options.pixels_per_mm;
  c.heat_options.max_abs_mm = design->number(root / "residual_scale_mm");
  c.heat_options.pixels_per_mm = page.options.pixels_per_mm;

  std::string html = "<p>Each fitted pad surface S(x, y) " + ref("(eq. 6–10)") +
                     " as the solid stage prints it, a height map over the pad (same colours as the contact areas, "
                     "iso-height lines every millimetre): on the support, where the members have points, S within "
                     "the members' height range; off it a smooth fall-off to the deepest supported level, so the "
                     "pad adds nothing no contact asked for (docs/design-notes.md). Beside it S on the support "
                     "alone, then its residual maps " +
                     ref("(Fig. 7)") +
                     ": for every member contact area, the residual z − S(x, y) of each point against the designed "
                     "tip and against the flat tip " +
                     math("S = 0") + ", on one shared colour scale of ± " +
                     page.general(*design, root / "residual_scale_mm") +
                     " mm (blue: object below the surface, red: above), set so that nearly all residuals of the "
                     "designed tips' own members fall inside it; the few beyond it saturate.</p>\n";
  for (std::size_t t = 0; t < fitted.tips.size(); ++t) html += tip_card(page, c, t);
  return html;
}

std::string solids_section(Page& page, const JsonFile* solids) {
  if (solids == nullptr) {
    page.notes.push_back("no solids.json");
    return note(
        "No <code>solids.json</code> in the folder: the solids are not built yet (run "
        "<code>tipforge solid DIR</code>).");
  }
  std::string html;
  html += "<p>Each printable solid " + ref("(Fig. 8)") +
          " in the mount's tip frame (x across the finger, y toward the object, z along the finger), rendered "
          "from its STL file in three orthographic views on one scale, with the checks run before it was "
          "written.";
  if (solids->has(root / "mount")) html += " Mount template: " + page.code(*solids, root / "mount") + ".";
  html += "</p>\n";
  const std::size_t n = solids->size(root / "tips");
  for (std::size_t t = 0; t < n; ++t) {
    const Ptr tip = root / "tips" / t;
    const std::string name = solids->string(tip / "name");
    html += "<div class=\"card\">\n<h3>Tip " + page.text(*solids, tip / "name") + " — " +
            page.code(*solids, tip / "stl") + "</h3>\n<div class=\"gallery\">";
    const std::filesystem::path stl = page.dir / solids->string(tip / "stl");
    std::error_code ec;
    if (std::filesystem::is_regular_file(stl, ec)) {
      const MeshLoadResult mesh = load_mesh(stl);
      const std::filesystem::path file = page.img_dir / ("solid_" + safe_name(name) + ".png");
      MeshRenderOptions options;
      options.views = tip_frame_views();
      options.view_size_px = page.options.view_size_px;
      write_mesh_views_png(file, mesh.mesh, options);
      html += page.image(file, "solid of tip " + name, "Front, side and top views of the STL file.");
    } else {
      html += note("Missing " + escape_html(stl.string()) + ".");
      page.notes.push_back("missing " + stl.string());
    }
    html += "<div><dl class=\"kv\">";
    html += "<dt>volume</dt><dd>" + page.fixed(*solids, tip / "volume_mm3", 1) + " mm³</dd>";
    if (solids->has(tip / "expected_volume_mm3")) {
      html += "<dt>independent estimate</dt><dd>" + page.fixed(*solids, tip / "expected_volume_mm3", 1) + " mm³</dd>";
    }
    html += "<dt>triangles</dt><dd>" + page.integer(*solids, tip / "triangles") + "</dd>";
    html += "<dt>valid</dt><dd>" + page.flag(*solids, tip / "valid", "yes", "NO") + "</dd>";
    for (const char* key : {"pad_shift_mm", "min_wall_over_slot_mm", "max_pad_height_mm", "floor_y_mm"}) {
      if (!solids->has(tip / key)) continue;
      html += "<dt><code>" + std::string(key) + "</code></dt><dd>" + page.fixed(*solids, tip / key, 3) + "</dd>";
    }
    html += "</dl></div></div>\n";
    if (solids->has(tip / "validation")) {
      html += "<table><tr><th>check</th><th>result</th><th>measured</th></tr>\n";
      const std::size_t checks = solids->size(tip / "validation");
      for (std::size_t c = 0; c < checks; ++c) {
        const Ptr p = tip / "validation" / c;
        html += "<tr><td>" + page.code(*solids, p / "name") + "</td><td>" +
                page.flag(*solids, p / "passed", "passed", "FAILED") + "</td><td>" + page.text(*solids, p / "detail") +
                "</td></tr>\n";
      }
      html += "</table>\n";
    }
    html += "</div>\n";
  }
  return html;
}

}  // namespace tipforge::report_detail
