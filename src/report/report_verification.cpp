// The verification section of the design review page (paper Fig. 10–11): planned grasps drawn on
// the objects, residuals designed vs flat, contact fractions and penetration, from `tipforge plan`'s
// plan.json files.
//
// The section reads plan files by structure rather than by one fixed layout: every JSON object
// with a boolean `feasible` (outside the searched lines) is one planned grasp of a tip pair; its
// contacts are `c1`, `c2` (with `n1`, `n2`, `t`) in it or in its `grasp`; its fingers are the
// entries of `fingers`; each value is looked up under the names listed below (first found wins) and
// printed with its own JSON pointer. docs/report.md lists the names.

#include "report_internal.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/geometry/shapes.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/report/render.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

namespace tipforge::report_detail {
namespace {

const Ptr root{};

/// `path` relative to `dir` when it lies inside it, else empty.
std::filesystem::path inside(const std::filesystem::path& dir, const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path d = std::filesystem::weakly_canonical(dir, ec);
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  std::filesystem::path rel = p.lexically_relative(d);
  if (rel.empty() || *rel.begin() == "..") return {};
  return rel;
}

/// Keys never searched for planned grasps: the search trace holds thousands of lines with c1, c2.
bool is_trace_key(const std::string& key) {
  return key.find("level") != std::string::npos || key.find("line") != std::string::npos ||
         key.find("searched") != std::string::npos || key.find("centres") != std::string::npos;
}

/// Pointers of every object with a boolean "feasible", depth first, in file order.
void find_plan_blocks(const nlohmann::json& node, const Ptr& ptr, std::vector<Ptr>& out, int depth) {
  if (depth > 6) return;
  if (node.is_object()) {
    if (node.contains("feasible") && node.at("feasible").is_boolean()) out.push_back(ptr);
    for (const auto& item : node.items()) {
      if (is_trace_key(item.key())) continue;
      find_plan_blocks(item.value(), ptr / item.key(), out, depth + 1);
    }
  } else if (node.is_array() && node.size() <= 64) {
    for (std::size_t i = 0; i < node.size(); ++i) find_plan_blocks(node[i], ptr / i, out, depth + 1);
  }
}

/// The first of `names` (relative pointers, "a/b") that exists under `base`, as a pointer.
std::optional<Ptr> first_of(const JsonFile& file, const Ptr& base, std::initializer_list<const char*> names,
                            bool numeric = true) {
  for (const char* name : names) {
    Ptr p = base;
    std::string part;
    std::istringstream parts(name);
    while (std::getline(parts, part, '/')) p = p / part;
    if (!file.has(p)) continue;
    const nlohmann::json& v = file.at(p);
    if (numeric ? v.is_number() : true) return p;
  }
  return std::nullopt;
}

bool is_vector3(const nlohmann::json& v) {
  return v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number();
}

Eigen::Vector3d vector3_at(const JsonFile& file, const Ptr& p) {
  return {file.number(p / 0), file.number(p / 1), file.number(p / 2)};
}

/// Where a block keeps its contacts: the block itself or its "grasp".
std::optional<Ptr> grasp_of(const JsonFile& file, const Ptr& block) {
  for (const Ptr& p : {block / "grasp", block}) {
    if (file.has(p / "c1") && file.has(p / "c2") && is_vector3(file.at(p / "c1")) && is_vector3(file.at(p / "c2"))) {
      return p;
    }
  }
  return std::nullopt;
}

/// A number cell: the first existing name under base, printed with `decimals`; empty when none.
std::string cell(Page& page, const JsonFile& file, const Ptr& base, std::initializer_list<const char*> names,
                 int decimals) {
  const std::optional<Ptr> p = first_of(file, base, names);
  return p ? page.fixed(file, *p, decimals) : std::string();
}

/// The names of the tips of a block: "tips" (strings) or fingers[].tip, as HTML.
std::string tips_of(Page& page, const JsonFile& file, const Ptr& block) {
  std::string html;
  const auto add = [&](const Ptr& p) {
    if (file.has(p) && file.at(p).is_string()) html += (html.empty() ? "" : " + ") + page.text(file, p);
  };
  if (file.has(block / "tips") && file.at(block / "tips").is_array()) {
    for (std::size_t i = 0; i < file.size(block / "tips"); ++i) add(block / "tips" / i);
  } else if (file.has(block / "fingers") && file.at(block / "fingers").is_array()) {
    for (std::size_t i = 0; i < file.size(block / "fingers"); ++i) add(block / "fingers" / i / "tip");
  } else {
    add(block / "tip");
  }
  return html.empty() ? "<code>" + escape_html(block.text) + "</code>" : html;
}

/// The object mesh a plan file names, in mm, with a caption; nullopt when none is found.
struct PlanObjectMesh {
  TriangleMesh mesh;
  std::string caption;
};

std::optional<PlanObjectMesh> plan_object_mesh(Page& page, const JsonFile& plan,
                                               const std::filesystem::path& plan_dir) {
  std::vector<Ptr> candidates;
  for (const char* key : {"file", "path", "mesh", "source"}) candidates.push_back(root / "object" / key);
  for (const char* key : {"object", "object_file", "object_path", "mesh"}) candidates.push_back(root / key);
  for (const Ptr& p : candidates) {
    if (!plan.has(p) || !plan.at(p).is_string()) continue;
    const std::string text = plan.string(p);
    // The unit: a scale or a unit name beside the path.
    const Ptr parent{p.text.substr(0, p.text.rfind('/'))};
    double scale = 1.0;
    if (const auto s = first_of(plan, parent, {"scale_to_mm", "object_scale_to_mm"})) {
      scale = plan.number(*s);
    } else if (const auto u = first_of(plan, parent, {"unit", "object_unit"}, false)) {
      if (plan.at(*u).is_string()) scale = parse_length_unit(plan.string(*u), plan.name + "#" + u->text);
    }
    std::error_code ec;
    for (const std::filesystem::path& file : {std::filesystem::path(text), plan_dir / text, page.dir / text}) {
      if (!std::filesystem::is_regular_file(file, ec)) continue;
      PlanObjectMesh out;
      out.mesh = load_mesh(file, scale).mesh;
      out.caption = page.code(plan, p);
      return out;
    }
    // A built-in training shape by name (tipforge shapes).
    const std::vector<std::string> shapes = training_shape_names();
    if (std::find(shapes.begin(), shapes.end(), text) != shapes.end()) {
      PlanObjectMesh out;
      out.mesh = make_training_shape(text).mesh;
      out.caption = "built-in shape " + page.code(plan, p);
      return out;
    }
  }
  return std::nullopt;
}

/// The object with the grasp's contacts, pads and axis, from across the grasp and along the fingers.
void write_grasp_picture(const std::filesystem::path& file, const TriangleMesh& object, const JsonFile& plan,
                         const Ptr& grasp, double pad_w, double pad_l) {
  const Eigen::Vector3d c1 = vector3_at(plan, grasp / "c1");
  const Eigen::Vector3d c2 = vector3_at(plan, grasp / "c2");
  const Eigen::Vector3d axis = (c2 - c1).normalized();
  Eigen::Vector3d t = plan.has(grasp / "t") && is_vector3(plan.at(grasp / "t")) ? vector3_at(plan, grasp / "t")
                                                                                : Eigen::Vector3d::UnitZ();
  t -= t.dot(axis) * axis;
  if (t.norm() < 1e-6) t = axis.unitOrthogonal();
  t.normalize();
  MeshRenderOptions options;
  // Oblique: the across view turned 40° about t and tilted 25° toward the viewer, so the pads show.
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(0.44, axis) * Eigen::AngleAxisd(0.70, t)).toRotationMatrix();
  options.views = {{"across the grasp (t up)", axis, t},
                   {"along the fingers", axis, t.cross(axis)},
                   {"oblique", (turn * axis).normalized(), (turn * t).normalized()}};
  options.view_size_px = 300;
  options.color = {190, 175, 150};
  options.feature_angle_deg = 0;
  const auto normal_at = [&](const char* key, const Eigen::Vector3d& fallback) {
    return plan.has(grasp / key) && is_vector3(plan.at(grasp / key)) ? vector3_at(plan, grasp / key) : fallback;
  };
  options.markers = {{c1, normal_at("n1", -axis), Rgb{220, 40, 30}, "c1"},
                     {c2, normal_at("n2", axis), Rgb{30, 90, 220}, "c2"}};
  options.segments.push_back({c1, c2, Rgb{20, 20, 20}, true});
  // Each pad as a rectangle in its fingertip frame: Z^F along the axis (toward the object), Y^F = t.
  for (int finger = 1; finger <= 2; ++finger) {
    const Eigen::Vector3d origin = finger == 1 ? c1 : c2;
    const Eigen::Vector3d z = finger == 1 ? axis : -axis;
    const Eigen::Vector3d x = t.cross(z);
    const Rgb colour = finger == 1 ? Rgb{220, 40, 30} : Rgb{30, 90, 220};
    const std::array<Eigen::Vector3d, 4> corners = {
        origin - x * pad_w / 2 - t * pad_l / 2, origin + x * pad_w / 2 - t * pad_l / 2,
        origin + x * pad_w / 2 + t * pad_l / 2, origin - x * pad_w / 2 + t * pad_l / 2};
    for (std::size_t k = 0; k < 4; ++k) options.segments.push_back({corners[k], corners[(k + 1) % 4], colour, false});
    options.segments.push_back({origin + t * pad_l / 2, origin + t * pad_l, colour, false});  // finger direction
  }
  write_mesh_views_png(file, object, options);
}

/// The tip names of a block's "tips" array (empty when absent).
std::vector<std::string> tip_names(const JsonFile& file, const Ptr& block) {
  std::vector<std::string> names;
  if (!file.has(block / "tips") || !file.at(block / "tips").is_array()) return names;
  for (const nlohmann::json& t : file.at(block / "tips")) {
    if (t.is_string()) names.push_back(t.get<std::string>());
  }
  return names;
}

/// The number at base/name, NaN when absent or not a number.
double number_or_nan(const JsonFile& file, const Ptr& p) {
  return file.has(p) && file.at(p).is_number() ? file.number(p) : std::nan("");
}

/// Bar charts of the residual RMS and the contact fraction per designed pair and finger against
/// the flat baseline (the block whose tips are all "flat"); empty when there is nothing to compare.
std::string comparison_charts(Page& page, const JsonFile& plan, const std::vector<Ptr>& blocks) {
  std::optional<Ptr> baseline;
  std::vector<Ptr> designed;
  for (const Ptr& block : blocks) {
    const std::vector<std::string> tips = tip_names(plan, block);
    const bool flat =
        !tips.empty() && std::all_of(tips.begin(), tips.end(), [](const std::string& t) { return t == "flat"; });
    if (flat && !baseline) {
      baseline = block;
    } else if (!flat) {
      designed.push_back(block);
    }
  }
  if (designed.empty()) return {};
  BarChart rms;
  rms.title = "Residual RMS per finger, designed vs flat";
  rms.y_label = "RMS residual, mm";
  rms.series = {"designed", "flat"};
  rms.values.assign(2, {});
  BarChart fraction = rms;
  fraction.title = "Contact fraction per finger, designed vs flat";
  fraction.y_label = "contact fraction";
  for (const Ptr& block : designed) {
    const std::vector<std::string> tips = tip_names(plan, block);
    for (int f = 0; f < 2; ++f) {
      const Ptr finger = block / "fingers" / f;
      std::string label = f < static_cast<int>(tips.size()) ? tips[static_cast<std::size_t>(f)] : "?";
      label += " on finger " + std::to_string(f + 1);
      rms.groups.push_back(label);
      fraction.groups.push_back(label);
      rms.values[0].push_back(number_or_nan(plan, finger / "residual_rms_mm"));
      fraction.values[0].push_back(number_or_nan(plan, finger / "contact_fraction"));
      const Ptr flat_finger = baseline ? *baseline / "fingers" / f : Ptr{"/-"};
      rms.values[1].push_back(baseline ? number_or_nan(plan, flat_finger / "residual_rms_mm") : std::nan(""));
      fraction.values[1].push_back(baseline ? number_or_nan(plan, flat_finger / "contact_fraction") : std::nan(""));
    }
  }
  const auto all_nan = [](const BarChart& c) {
    for (const auto& row : c.values) {
      for (double v : row) {
        if (!std::isnan(v)) return false;
      }
    }
    return true;
  };
  std::string html = "<div class=\"gallery\">";
  for (BarChart* c : {&rms, &fraction}) {
    if (all_nan(*c)) continue;
    const std::filesystem::path file = page.img_dir / ("compare_" + std::to_string(page.images.size()) + ".png");
    write_bar_chart_png(file, *c, std::max(360, 120 * static_cast<int>(c->groups.size()) + 80), 280);
    html += page.image(file, c->title, escape_html(c->title) + " (values of the table above).");
  }
  return html + "</div>\n";
}

}  // namespace

std::vector<JsonFile> load_plan_files(Page& page, const std::vector<std::filesystem::path>& plan_files) {
  std::error_code ec;
  // Folders stand for their summary.json or plan.json; a summary (several objects) for the plan
  // files it lists.
  std::vector<std::filesystem::path> given = plan_files;
  if (given.empty() && std::filesystem::is_regular_file(page.dir / "plan.json", ec))
    given.push_back(page.dir / "plan.json");
  std::vector<std::filesystem::path> files;
  for (const std::filesystem::path& item : given) {
    std::filesystem::path file = item;
    if (std::filesystem::is_directory(item, ec)) {
      file = std::filesystem::is_regular_file(item / "summary.json", ec) ? item / "summary.json" : item / "plan.json";
    }
    if (!std::filesystem::is_regular_file(file, ec)) {
      throw IoError(file.string() + ": no such file (expected a plan.json or summary.json written by tipforge plan)");
    }
    const JsonFile probe = load_json_file(file.parent_path(), file.filename().string());
    if (probe.has(root / "schema") && probe.at(root / "schema").is_string() &&
        probe.string(root / "schema") == "tipforge.plan-summary/1") {
      const std::size_t n = probe.size(root / "results");
      std::set<std::string> seen;
      for (std::size_t i = 0; i < n; ++i) {
        const std::string plan = probe.string(root / "results" / i / "plan");
        if (seen.insert(plan).second) files.push_back(file.parent_path() / plan);
      }
      continue;
    }
    files.push_back(file);
  }
  std::vector<JsonFile> plans;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::filesystem::path rel = inside(page.dir, files[i]);
    if (!rel.empty()) {
      plans.push_back(load_json_file(page.dir, rel.generic_string()));
      continue;
    }
    // Outside the design folder: keep a copy beside the page so data-src names a file of the folder.
    std::ifstream in(files[i], std::ios::binary);
    if (!in) throw IoError(files[i].string() + ": cannot open (expected a plan.json written by tipforge plan)");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string name = "plan_" + std::to_string(i) + ".json";
    write_text_file_atomically(page.out_dir / name, text.str());
    plans.push_back(load_json_file(page.dir, "report/" + name));
    plans.back().origin = files[i];
  }
  return plans;
}

namespace {

// The block's leading cells: name, tips, feasibility (with the reason), collision, width and cost.
std::string block_head_cells(Page& page, const JsonFile& plan, const Ptr& block) {
  std::string feasible = page.flag(plan, block / "feasible");
  if (!plan.at(block / "feasible").get<bool>() && plan.has(block / "reason") && plan.at(block / "reason").is_string()) {
    feasible += ": " + page.text(plan, block / "reason");
  }
  const Ptr collision = block / "collision";
  const auto is_true = [&](const Ptr& p) { return plan.has(p) && plan.at(p).is_boolean() && plan.at(p).get<bool>(); };
  const std::string collision_html =
      is_true(collision / "checked") && plan.has(collision / "collides") && plan.at(collision / "collides").is_boolean()
          ? page.choice(plan, collision / "collides", "collides", "free")
          : std::string("not checked");
  return "<td>" + (block.text.empty() ? std::string("top level") : "<code>" + escape_html(block.text) + "</code>") +
         "</td><td>" + tips_of(page, plan, block) + "</td><td>" + feasible + "</td><td>" + collision_html +
         "</td><td class=\"n\">" + cell(page, plan, block, {"width_mm", "grasp/width_mm"}, 2) +
         "</td><td class=\"n\">" + cell(page, plan, block, {"cost_mm2", "cost", "grasp/cost_mm2"}, 3) + "</td>";
}

// RMS, max |r|, contact fraction and penetration of a finger (or of a block without fingers).
std::string match_cells(Page& page, const JsonFile& plan, const Ptr& base) {
  return "<td class=\"n\">" + cell(page, plan, base, {"residual_rms_mm", "residual/rms_mm", "rms_mm"}, 3) +
         "</td><td class=\"n\">" + cell(page, plan, base, {"residual_max_mm", "residual/max_mm", "max_mm"}, 3) +
         "</td><td class=\"n\">" + cell(page, plan, base, {"contact_fraction"}, 3) + "</td><td class=\"n\">" +
         cell(page, plan, base, {"penetration_mm"}, 3) + "</td></tr>\n";
}

// Fig. 11: one row per planned grasp and finger.
std::string grasp_table(Page& page, const JsonFile& plan, const std::vector<Ptr>& blocks) {
  std::string html =
      "<table><tr><th>block</th><th>tips</th><th>feasible</th><th>collision</th><th class=\"n\">width, mm</th>"
      "<th class=\"n\">cost, mm²</th><th class=\"n\">finger</th><th>tip</th><th class=\"n\">RMS, mm</th>"
      "<th class=\"n\">max |r|, mm</th><th class=\"n\">contact fraction</th>"
      "<th class=\"n\">penetration, mm</th></tr>\n";
  for (const Ptr& block : blocks) {
    const std::string head = block_head_cells(page, plan, block);
    const Ptr fingers = block / "fingers";
    const std::size_t n_fingers =
        plan.has(fingers) && plan.at(fingers).is_array() ? plan.size(fingers) : static_cast<std::size_t>(0);
    if (n_fingers == 0) html += "<tr>" + head + "<td></td><td></td>" + match_cells(page, plan, block);
    for (std::size_t f = 0; f < n_fingers; ++f) {
      const Ptr finger = fingers / f;
      const std::optional<Ptr> tip = first_of(plan, finger, {"tip"}, false);
      html += "<tr>" + (f == 0 ? head : "<td></td><td></td><td></td><td></td><td></td><td></td>") + "<td class=\"n\">" +
              cell(page, plan, finger, {"finger"}, 0) + "</td><td>" +
              (tip && plan.at(*tip).is_string() ? page.text(plan, *tip) : std::string()) + "</td>" +
              match_cells(page, plan, finger);
    }
  }
  return html + "</table>\n";
}

// Fig. 10: each feasible grasp drawn on the object; `picture` numbers the files across plans.
std::string grasp_gallery(Page& page, const JsonFile& plan, const std::vector<Ptr>& blocks, const TriangleMesh& object,
                          const PadSize& pad, std::size_t& picture) {
  std::string html = "<div class=\"gallery\">";
  for (const Ptr& block : blocks) {
    const std::optional<Ptr> grasp = grasp_of(plan, block);
    if (!grasp) continue;
    const nlohmann::json& feasible = plan.at(block / "feasible");
    if (!feasible.get<bool>()) continue;
    const std::filesystem::path file = page.img_dir / ("grasp_" + std::to_string(picture++) + ".png");
    write_grasp_picture(file, object, plan, *grasp, pad.width_mm, pad.length_mm);
    std::string caption = tips_of(page, plan, block) + ": " + math("c<sub>1</sub>") + " " +
                          page.vector3(plan, *grasp / "c1", 5) + ", " + math("c<sub>2</sub>") + " " +
                          page.vector3(plan, *grasp / "c2", 5);
    html += page.image(file, "planned grasp " + block.text, caption);
  }
  return html + "</div>\n";
}

std::string plan_card(Page& page, const JsonFile& plan, const PadSize& pad, std::size_t& picture) {
  const std::filesystem::path plan_dir = (plan.origin.empty() ? plan.path : plan.origin).parent_path();
  std::string html = "<div class=\"card\">\n<h3>Plan <code>" + escape_html(plan.name) + "</code>";
  if (!plan.origin.empty()) html += " (a copy of <code>" + escape_html(plan.origin.string()) + "</code>)";
  html += "</h3>\n";
  std::vector<Ptr> blocks;
  find_plan_blocks(plan.doc, root, blocks, 0);
  const std::optional<PlanObjectMesh> object = plan_object_mesh(page, plan, plan_dir);
  if (object) {
    html += "<p>Object: " + object->caption + ".</p>\n";
  } else {
    html += note("The plan names no object mesh the report can find: no pictures.");
  }
  if (blocks.empty()) {
    html += note("No planned grasp (no object with a <code>feasible</code> flag) in this file.");
    return html + "</div>\n";
  }
  html += grasp_table(page, plan, blocks);
  // Fig. 11: per designed pair and finger, the designed tip against the flat baseline.
  html += comparison_charts(page, plan, blocks);
  if (object) html += grasp_gallery(page, plan, blocks, object->mesh, pad, picture);
  return html + "</div>\n";
}

}  // namespace

std::string verification_section(Page& page, const std::vector<JsonFile>& plans, const JsonFile* design) {
  if (plans.empty()) {
    page.notes.push_back("no verification run");
    return note(
        "No verification run: no <code>plan.json</code> was given or found in the folder (run "
        "<code>tipforge plan</code> with this design and an object, then "
        "<code>tipforge report DIR --plan OUT/plan.json</code>).");
  }
  PadSize pad{15, 20};
  if (design != nullptr && design->has(root / "pad" / "w") && design->has(root / "pad" / "l")) {
    pad = PadSize{design->number(root / "pad" / "w"), design->number(root / "pad" / "l")};
  }
  std::string html;
  html += "<p>Planned grasps " + ref("(Alg. 2)") + " of the tip pairs on each object " + ref("(Fig. 10)") +
          ": the object mesh with the contacts " + math("c<sub>1</sub>") + " (red) and " + math("c<sub>2</sub>") +
          " (blue), the pads as rectangles and the grasp axis dashed; then the match per finger, designed "
          "tips against the flat baseline " +
          ref("(Fig. 11)") + ": cost " + ref("(eq. 12)") +
          ", RMS and largest residual of the contact area against the printed pad, the share of the pad "
          "within the contact tolerance of the object, and the deepest pad penetration.</p>\n";
  std::size_t picture = 0;
  for (const JsonFile& plan : plans) html += plan_card(page, plan, pad, picture);
  return html;
}

}  // namespace tipforge::report_detail
