// The verification section of the design review page (paper Fig. 10–11): planned grasps on the
// objects, residuals designed vs flat, contact fractions and penetration, from `tipforge plan`'s
// plan.json files.

#include "report_internal.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <fstream>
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
  const std::filesystem::path rel = p.lexically_relative(d);
  if (rel.empty() || *rel.begin() == "..") return {};
  return rel;
}

}  // namespace

std::vector<JsonFile> load_plan_files(Page& page, const std::vector<std::filesystem::path>& plan_files) {
  std::vector<std::filesystem::path> files = plan_files;
  std::error_code ec;
  if (files.empty() && std::filesystem::is_regular_file(page.dir / "plan.json", ec))
    files.push_back(page.dir / "plan.json");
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
  }
  return plans;
}

std::string verification_section(Page& page, const std::vector<JsonFile>& plans) {
  if (plans.empty()) {
    page.notes.push_back("no verification run");
    return note(
        "No verification run: no <code>plan.json</code> was given or found in the folder (run "
        "<code>tipforge plan</code> with this design and an object, then "
        "<code>tipforge report DIR --plan OUT/plan.json</code>).");
  }
  std::string html;
  for (const JsonFile& plan : plans) {
    html += "<div class=\"card\">\n<h3>" + escape_html(plan.name) + "</h3>\n";
    html += "<dl class=\"kv\">";
    for (const auto& item : plan.doc.items()) {
      const Ptr p = root / item.key();
      if (item.value().is_number()) {
        html += "<dt><code>" + escape_html(item.key()) + "</code></dt><dd>" + page.general(plan, p) + "</dd>";
      } else if (item.value().is_string()) {
        html += "<dt><code>" + escape_html(item.key()) + "</code></dt><dd>" + page.text(plan, p) + "</dd>";
      } else if (item.value().is_boolean()) {
        html += "<dt><code>" + escape_html(item.key()) + "</code></dt><dd>" + page.flag(plan, p) + "</dd>";
      }
    }
    html += "</dl>\n</div>\n";
  }
  return html;
}

}  // namespace tipforge::report_detail
