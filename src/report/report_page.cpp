#include "tipforge/report/report_page.hpp"

#include "report_internal.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/version.hpp"
#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/point_cloud_io.hpp"
#include "tipforge/report/plots.hpp"
#include "tipforge/report/render.hpp"
#include "tipforge/stage_files/clusters_file.hpp"
#include "tipforge/stage_files/design_file.hpp"
#include "tipforge/stage_files/provenance.hpp"
#include "tipforge/stage_files/solids_file.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

namespace tipforge {
namespace report_detail {

std::string escape_html(const std::string& text) {
  return escape_markup(text);
}

std::string format_fixed(double value, int decimals) {
  return format_number(value, decimals, NumberStyle::fixed);
}

std::string format_general(double value, int significant) {
  return format_number(value, significant);
}

Ptr Ptr::operator/(const std::string& key) const {
  std::string escaped;
  for (char c : key) {
    if (c == '~') {
      escaped += "~0";
    } else if (c == '/') {
      escaped += "~1";
    } else {
      escaped += c;
    }
  }
  return Ptr{text + "/" + escaped};
}

Ptr Ptr::operator/(std::size_t index) const {
  return Ptr{text + "/" + std::to_string(index)};
}

JsonFile load_json_file(const std::filesystem::path& dir, const std::string& name) {
  JsonFile file;
  file.name = name;
  file.path = dir / name;
  std::ifstream in(file.path, std::ios::binary);
  if (!in) throw IoError(file.path.string() + ": cannot open (expected the JSON file written by tipforge)");
  try {
    file.doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(file.path.string() + ": not valid JSON: " + e.what());
  }
  if (!file.doc.is_object()) throw InvalidInput(file.path.string() + ": expected a JSON object at the top level");
  return file;
}

const nlohmann::json& JsonFile::at(const Ptr& ptr) const {
  const nlohmann::json::json_pointer pointer(ptr.text);
  if (!doc.contains(pointer)) throw InvalidInput(path.string() + ": " + ptr.text + ": missing (the report needs it)");
  return doc.at(pointer);
}

bool JsonFile::has(const Ptr& ptr) const {
  return doc.contains(nlohmann::json::json_pointer(ptr.text));
}

double JsonFile::number(const Ptr& ptr) const {
  const nlohmann::json& v = at(ptr);
  if (!v.is_number()) throw InvalidInput(path.string() + ": " + ptr.text + ": expected a number, got " + v.dump());
  return v.get<double>();
}

std::string JsonFile::string(const Ptr& ptr) const {
  const nlohmann::json& v = at(ptr);
  if (!v.is_string()) throw InvalidInput(path.string() + ": " + ptr.text + ": expected a string, got " + v.dump());
  return v.get<std::string>();
}

std::size_t JsonFile::size(const Ptr& ptr) const {
  const nlohmann::json& v = at(ptr);
  if (!v.is_array()) throw InvalidInput(path.string() + ": " + ptr.text + ": expected an array, got " + v.dump());
  return v.size();
}

std::string Page::src(const JsonFile& file, const Ptr& ptr) const {
  return escape_html(file.name + "#" + ptr.text);
}

std::string Page::fixed(const JsonFile& file, const Ptr& ptr, int decimals) {
  const double v = file.number(ptr);
  ++numbers;
  return "<span class=\"num\" data-src=\"" + src(file, ptr) + "\">" + format_fixed(v, decimals) + "</span>";
}

std::string Page::general(const JsonFile& file, const Ptr& ptr, int significant) {
  const double v = file.number(ptr);
  ++numbers;
  return "<span class=\"num\" data-src=\"" + src(file, ptr) + "\">" + format_general(v, significant) + "</span>";
}

std::string Page::integer(const JsonFile& file, const Ptr& ptr) {
  const nlohmann::json& v = file.at(ptr);
  if (!v.is_number_integer() && !v.is_number_unsigned()) {
    throw InvalidInput(file.path.string() + ": " + ptr.text + ": expected an integer, got " + v.dump());
  }
  ++numbers;
  return "<span class=\"num\" data-src=\"" + src(file, ptr) + "\">" + v.dump() + "</span>";
}

std::string Page::text(const JsonFile& file, const Ptr& ptr) {
  return "<span data-src=\"" + src(file, ptr) + "\">" + escape_html(file.string(ptr)) + "</span>";
}

std::string Page::code(const JsonFile& file, const Ptr& ptr) {
  return "<code data-src=\"" + src(file, ptr) + "\">" + escape_html(file.string(ptr)) + "</code>";
}

std::string Page::flag(const JsonFile& file, const Ptr& ptr, const std::string& yes, const std::string& no) {
  const nlohmann::json& v = file.at(ptr);
  if (!v.is_boolean()) throw InvalidInput(file.path.string() + ": " + ptr.text + ": expected true or false");
  const bool b = v.get<bool>();
  return "<span class=\"" + std::string(b ? "pass" : "fail") + "\" data-src=\"" + src(file, ptr) + "\" data-bool=\"" +
         (b ? "true" : "false") + "\">" + escape_html(b ? yes : no) + "</span>";
}

std::string Page::choice(const JsonFile& file, const Ptr& ptr, const std::string& yes, const std::string& no) {
  const nlohmann::json& v = file.at(ptr);
  if (!v.is_boolean()) throw InvalidInput(file.path.string() + ": " + ptr.text + ": expected true or false");
  const bool b = v.get<bool>();
  return "<span data-src=\"" + src(file, ptr) + "\" data-bool=\"" + (b ? "true" : "false") + "\">" +
         escape_html(b ? yes : no) + "</span>";
}

std::string Page::vector3_fixed(const JsonFile& file, const Ptr& ptr, int decimals) {
  if (file.size(ptr) != 3) throw InvalidInput(file.path.string() + ": " + ptr.text + ": expected 3 numbers");
  return "(" + fixed(file, ptr / 0, decimals) + ", " + fixed(file, ptr / 1, decimals) + ", " +
         fixed(file, ptr / 2, decimals) + ")";
}

std::string Page::vector3(const JsonFile& file, const Ptr& ptr, int significant) {
  if (file.size(ptr) != 3) throw InvalidInput(file.path.string() + ": " + ptr.text + ": expected 3 numbers");
  return "(" + general(file, ptr / 0, significant) + ", " + general(file, ptr / 1, significant) + ", " +
         general(file, ptr / 2, significant) + ")";
}

std::string Page::image(const std::filesystem::path& file, const std::string& alt, const std::string& caption) {
  images.push_back(file);
  const std::string rel = "img/" + file.filename().string();
  std::string html = "<figure><img src=\"" + escape_html(rel) + "\" alt=\"" + escape_html(alt) + "\">";
  if (!caption.empty()) html += "<figcaption>" + caption + "</figcaption>";
  return html + "</figure>";
}

std::string note(const std::string& html) {
  return "<p class=\"note\">" + html + "</p>\n";
}

std::string math(const std::string& html) {
  return "<span class=\"math\">" + html + "</span>";
}

std::string ref(const std::string& text) {
  return "<span class=\"ref\">" + escape_html(text) + "</span>";
}

}  // namespace report_detail

namespace {

using namespace report_detail;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open (expected a report template file)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_all(std::string& text, const std::string& key, const std::string& value, const std::filesystem::path& file,
                 bool required) {
  const std::string token = "{{" + key + "}}";
  std::size_t pos = text.find(token);
  if (pos == std::string::npos && required) {
    throw InvalidInput(file.string() + ": the report template lacks the placeholder " + token);
  }
  while (pos != std::string::npos) {
    text.replace(pos, token.size(), value);
    pos = text.find(token, pos + value.size());
  }
}

// Test aid: after load, every <img> says whether it decoded, and script errors land on <body>.
const char* image_check_script = R"(<script>
window.addEventListener('error', function (e) {
  document.body.setAttribute('data-script-errors', (document.body.getAttribute('data-script-errors') || '') + e.message + ';');
});
window.addEventListener('load', function () {
  var images = document.images, ok = 0;
  for (var i = 0; i < images.length; ++i) {
    var loaded = images[i].complete && images[i].naturalWidth > 0;
    images[i].setAttribute('data-loaded', loaded ? 'yes' : 'no');
    if (loaded) ++ok;
  }
  document.body.setAttribute('data-images-total', String(images.length));
  document.body.setAttribute('data-images-ok', String(ok));
  document.body.setAttribute('data-checked', 'yes');
});
</script>)";

/// Removes pictures of an earlier run that the page no longer shows.
void remove_stale_images(const std::filesystem::path& img_dir, const std::vector<std::filesystem::path>& keep) {
  std::set<std::string> names;
  for (const auto& p : keep) names.insert(p.filename().string());
  std::error_code ec;
  if (!std::filesystem::is_directory(img_dir, ec)) return;
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(img_dir, ec)) {
    const std::string ext = entry.path().extension().string();
    if ((ext == ".png" || ext == ".svg") && names.count(entry.path().filename().string()) == 0) {
      stale.push_back(entry.path());
    }
  }
  for (const auto& p : stale) std::filesystem::remove(p, ec);
}

/// The design folder's stage files the page reads; only clusters.json is required.
struct ReportInputs {
  JsonFile clusters;
  std::optional<JsonFile> design;
  std::optional<JsonFile> residuals;
  std::optional<JsonFile> solids;
};

/// solids.json read with its reader, from the same job and design as the folder's, and its STL
/// files the ones it wrote.
void check_solids(const std::filesystem::path& dir, const std::optional<Design>& design, const ClustersFile& clusters) {
  const SolidsFile solids = load_solids(dir / "solids.json");
  if (design) {
    check_same_job("design.json", design->job_hash, "solids.json", solids.job_hash);
    check_input_hash((dir / "solids.json").string(), solids.inputs, "design", dir / "design.json");
  } else {
    check_same_job("clusters.json", clusters.job_hash, "solids.json", solids.job_hash);
  }
  std::error_code ec;
  for (std::size_t t = 0; t < solids.tips.size(); ++t) {
    const std::filesystem::path stl = dir / solids.tips[t].stl;
    if (!std::filesystem::is_regular_file(stl, ec)) continue;  // the page notes a missing STL
    check_file_hash(stl, solids.tips[t].stl_hash, "solids.json: tips[" + std::to_string(t) + "].stl_hash");
  }
}

/// The stage files read with the stages' own readers, so the page shows nothing fit, solid or plan
/// would refuse (unknown schema, K = 0, assignments out of range, no tips, …), and checked to come
/// from one run: the same job, design.json made from this clusters.json, solids.json from this
/// design.json, the area PLYs and STLs the ones their stage wrote (docs/file-formats.md,
/// "Provenance").
void check_report_inputs(const std::filesystem::path& dir, bool has_design, bool has_solids) {
  const ClustersFile clusters = load_clusters(dir / "clusters.json");
  std::error_code ec;
  for (std::size_t i = 0; i < clusters.areas.size(); ++i) {
    const std::filesystem::path ply = dir / clusters.areas[i].file;
    if (!std::filesystem::is_regular_file(ply, ec)) continue;  // the page notes a missing area
    check_file_hash(ply, clusters.areas[i].hash, "clusters.json: areas[" + std::to_string(i) + "].hash");
  }
  std::optional<Design> design;
  if (has_design) {
    design = load_design(dir / "design.json");
    check_same_job("clusters.json", clusters.job_hash, "design.json", design->job_hash);
    check_input_hash((dir / "design.json").string(), design->inputs, "clusters", dir / "clusters.json");
  }
  if (has_solids) check_solids(dir, design, clusters);
}

/// The `inputs[]` a stage file records (empty when it has none; the checks then name the missing
/// role).
std::vector<InputRecord> recorded_inputs(const JsonFile& file) {
  const Ptr root{};
  std::vector<InputRecord> inputs;
  if (!file.has(root / "inputs") || !file.at(root / "inputs").is_array()) return inputs;
  for (std::size_t i = 0; i < file.size(root / "inputs"); ++i) {
    const Ptr p = root / "inputs" / i;
    inputs.push_back({file.string(p / "role"), file.string(p / "path"), file.string(p / "hash")});
  }
  return inputs;
}

/// residuals.json of the folder's design.json: its schema, its job and the design it was made from.
void check_residuals(const std::filesystem::path& dir, const JsonFile& design, const JsonFile& residuals) {
  const Ptr root{};
  const std::string name = residuals.path.string();
  if (!residuals.has(root / "schema") || !residuals.at(root / "schema").is_string() ||
      residuals.string(root / "schema") != "tipforge.residuals/1") {
    throw InvalidInput(
        name + ": schema: expected \"tipforge.residuals/1\"" +
        (residuals.has(root / "schema") ? ", got " + residuals.at(root / "schema").dump() : ", missing"));
  }
  const std::string job =
      residuals.has(root / "job" / "hash") ? residuals.string(root / "job" / "hash") : std::string();
  check_same_job("design.json", design.string(root / "job" / "hash"), name, job);
  check_input_hash(name, recorded_inputs(residuals), "design", dir / "design.json");
}

ReportInputs load_report_inputs(const std::filesystem::path& dir) {
  std::error_code ec;
  const bool has_design = std::filesystem::is_regular_file(dir / "design.json", ec);
  const bool has_solids = std::filesystem::is_regular_file(dir / "solids.json", ec);
  ReportInputs in{load_json_file(dir, "clusters.json"), std::nullopt, std::nullopt, std::nullopt};
  check_report_inputs(dir, has_design, has_solids);
  if (has_design) in.design = load_json_file(dir, "design.json");
  if (std::filesystem::is_regular_file(dir / "residuals" / "residuals.json", ec)) {
    in.residuals = load_json_file(dir, "residuals/residuals.json");
    if (in.design) check_residuals(dir, *in.design, *in.residuals);
  }
  if (has_solids) in.solids = load_json_file(dir, "solids.json");
  return in;
}

/// A `tipforge check` file names the tip STLs it checked (and the solids.json beside them): each
/// one that is a file of this folder (by file name) must be the folder's file as it was checked.
/// A check of tips that are not the folder's (a scan of a print, say) is shown as it is, with a
/// note.
void check_check_provenance(Page& page, const std::filesystem::path& dir, const JsonFile& plan,
                            const std::string& name) {
  const std::vector<InputRecord> inputs = recorded_inputs(plan);
  std::size_t tips_here = 0;
  std::error_code ec;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i].role != "tip" && inputs[i].role != "solids") continue;
    const std::filesystem::path here = dir / std::filesystem::path(inputs[i].path).filename();
    if (!std::filesystem::is_regular_file(here, ec)) continue;
    check_file_hash(here, inputs[i].hash, name + ": inputs[" + std::to_string(i) + "].hash (" + inputs[i].path + ")");
    if (inputs[i].role == "tip") ++tips_here;
  }
  if (tips_here == 0) page.notes.push_back(name + ": a check of tips that are not files of this folder");
}

/// A `tipforge plan` file must be of the folder's job and design.json; a `tipforge check` file
/// must have checked the folder's tip files as they are now (check_check_provenance).
void check_plan_provenance(Page& page, const std::filesystem::path& dir, const ReportInputs& in, const JsonFile& plan) {
  const Ptr root{};
  const std::string name = (plan.origin.empty() ? plan.path : plan.origin).string();
  const std::string command =
      plan.has(root / "command") && plan.at(root / "command").is_string() ? plan.string(root / "command") : "";
  if (command == "check") check_check_provenance(page, dir, plan, name);
  if (!in.design || command != "plan") return;
  const std::string job = plan.has(root / "job_hash") && plan.at(root / "job_hash").is_string()
                              ? plan.string(root / "job_hash")
                              : std::string();
  check_same_job("design.json", in.design->string(root / "job" / "hash"), name, job);
  check_input_hash(name, recorded_inputs(plan), "design", dir / "design.json");
}

struct Section {
  std::string id;
  std::string title;
  std::string html;
};

std::vector<Section> page_sections(Page& page, const ReportInputs& in, const std::vector<JsonFile>& plans) {
  const JsonFile* design = in.design ? &*in.design : nullptr;
  const JsonFile* residuals = in.residuals ? &*in.residuals : nullptr;
  const JsonFile* solids = in.solids ? &*in.solids : nullptr;
  std::vector<Section> sections;
  sections.push_back({"summary", "Summary", summary_section(page, in.clusters, design, solids)});
  sections.push_back({"job", "The job", job_section(page, in.clusters, design)});
  sections.push_back({"elbow", "Number of primitives", elbow_section(page, in.clusters)});
  sections.push_back({"primitives", "Contact primitives", primitives_section(page, in.clusters, design)});
  sections.push_back(
      {"surfaces", "Fingertip surfaces and residuals", surfaces_section(page, in.clusters, design, residuals)});
  sections.push_back({"solids", "Printable solids", solids_section(page, solids)});
  sections.push_back({"verification", "Verification", verification_section(page, plans, design)});
  sections.push_back({"stability", "Grasp stability", stability_section(page, plans)});
  return sections;
}

// The page template with its placeholders filled.
std::string fill_page_template(Page& page, const std::filesystem::path& templates, const JsonFile& clusters,
                               const std::vector<Section>& sections) {
  const std::filesystem::path page_template = templates / "report" / "page.html";
  std::string nav;
  std::string content;
  for (const Section& s : sections) {
    nav += "<a href=\"#" + s.id + "\">" + escape_html(s.title) + "</a>";
    content += "<section id=\"" + s.id + "\">\n<h2>" + escape_html(s.title) + "</h2>\n" + s.html + "</section>\n";
  }
  std::string html = read_text(page_template);
  std::string style = read_text(templates / "report" / "style.css");
  std::string subtitle =
      "Design folder <code>" + escape_html(std::filesystem::absolute(page.dir).lexically_normal().string()) + "</code>";
  if (clusters.has(Ptr{} / "job" / "path")) subtitle += ", job " + page.code(clusters, Ptr{} / "job" / "path");
  replace_all(html, "title", "tipforge design review", page_template, true);
  replace_all(html, "subtitle", subtitle, page_template, false);
  replace_all(html, "version", escape_html(version()), page_template, false);
  replace_all(html, "style", style, page_template, false);
  replace_all(html, "nav", nav, page_template, false);
  replace_all(html, "script", page.options.image_check_script ? image_check_script : "", page_template, false);
  replace_all(html, "content", content, page_template, true);  // last: the content holds no placeholders
  return html;
}

}  // namespace

ReportResult write_report(const std::filesystem::path& dir, const ReportOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw IoError(dir.string() + ": not a folder (expected a design folder written by tipforge design)");
  }
  if (!(options.pixels_per_mm > 0) || options.pixels_per_mm > 100) {
    throw InvalidInput("report: pixels_per_mm must be in (0, 100]");
  }
  const std::filesystem::path templates =
      options.templates_dir.empty() ? find_templates_dir(std::nullopt, {}) : options.templates_dir;

  Page page;
  page.dir = dir;
  page.out_dir = dir / "report";
  page.img_dir = page.out_dir / "img";
  page.options = options;
  std::filesystem::create_directories(page.img_dir, ec);
  if (ec) throw IoError(page.img_dir.string() + ": cannot create folder: " + ec.message());

  const ReportInputs inputs = load_report_inputs(dir);
  const std::vector<JsonFile> plans = load_plan_files(page, options.plan_files);
  for (const JsonFile& plan : plans) check_plan_provenance(page, dir, inputs, plan);
  const std::vector<Section> sections = page_sections(page, inputs, plans);
  const std::string html = fill_page_template(page, templates, inputs.clusters, sections);

  ReportResult result;
  result.index_html = page.out_dir / "index.html";
  write_text_file_atomically(result.index_html, html);
  remove_stale_images(page.img_dir, page.images);
  result.images = page.images;
  result.numbers = page.numbers;
  for (const Section& s : sections) result.sections.push_back(s.id);
  result.notes = page.notes;
  log_info("report: " + result.index_html.string() + " (" + std::to_string(result.images.size()) + " pictures, " +
           std::to_string(result.numbers) + " numbers)");
  return result;
}

}  // namespace tipforge
