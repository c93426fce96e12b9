// The stability section of the design review page (paper Figs. 13 and 14): per object and
// designed pair, the pull test's stability (min_n) against the flat baseline's with the pull cap
// drawn as a line, and the share of perturbed executions that still hold, from `tipforge plan`'s
// plan.json files (docs/stability.md). Every number of the table carries its JSON pointer; the
// charts draw the table's values.

#include "report_internal.hpp"
#include "tipforge/report/render.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace tipforge::report_detail {
namespace {

const Ptr root{};

/// One bar group of Fig. 13: a designed pair's block and its object's flat baseline.
struct StabilityRow {
  const JsonFile* plan = nullptr;
  Ptr designed;  ///< the pair's block (the top level or other_pairs/i)
  Ptr flat;      ///< the flat baseline's block
};

/// The designed pairs of a plan.json (`tipforge.plan/1` layout: the first pair at the top level,
/// the others under other_pairs) with its flat block.
std::vector<StabilityRow> stability_rows(const JsonFile& plan) {
  std::vector<StabilityRow> rows;
  if (!plan.has(root / "flat") || !plan.at(root / "flat").is_object()) return rows;
  if (plan.has(root / "feasible")) rows.push_back({&plan, root, root / "flat"});
  if (plan.has(root / "other_pairs") && plan.at(root / "other_pairs").is_array()) {
    for (std::size_t i = 0; i < plan.size(root / "other_pairs"); ++i) {
      rows.push_back({&plan, root / "other_pairs" / i, root / "flat"});
    }
  }
  return rows;
}

bool is_number(const JsonFile& file, const Ptr& p) {
  return file.has(p) && file.at(p).is_number();
}

double value_or_nan(const JsonFile& file, const Ptr& p) {
  return is_number(file, p) ? file.number(p) : std::nan("");
}

/// A table cell of the number at p with `decimals`, or a dash when the block has none.
std::string cell(Page& page, const JsonFile& file, const Ptr& p, int decimals) {
  return "<td class=\"n\">" + (is_number(file, p) ? page.fixed(file, p, decimals) : std::string("&ndash;")) + "</td>";
}

/// "A + B" of a block's tips, each with its data-src; the block's pointer when it names none.
std::string pair_html(Page& page, const JsonFile& file, const Ptr& block) {
  std::string html;
  if (file.has(block / "tips") && file.at(block / "tips").is_array()) {
    for (std::size_t i = 0; i < file.size(block / "tips"); ++i) {
      if (!file.at(block / "tips" / i).is_string()) continue;
      html += (html.empty() ? "" : " + ") + page.text(file, block / "tips" / i);
    }
  }
  return html.empty() ? "<code>" + escape_html(block.text.empty() ? "/" : block.text) + "</code>" : html;
}

/// The object's name (with its data-src) or the plan file's name.
std::string object_html(Page& page, const JsonFile& file) {
  if (file.has(root / "object" / "name") && file.at(root / "object" / "name").is_string()) {
    return page.code(file, root / "object" / "name");
  }
  return "<code>" + escape_html(file.name) + "</code>";
}

/// A chart label for group `index`: the object's name and the pair (PNG text, no data-src needed:
/// the table's row of the same index shows them with their sources).
std::string group_label(const StabilityRow& row) {
  const JsonFile& f = *row.plan;
  std::string label = f.has(root / "object" / "name") && f.at(root / "object" / "name").is_string()
                          ? f.string(root / "object" / "name")
                          : f.name;
  if (label.rfind("Ycb", 0) == 0 && label.size() > 3) label = label.substr(3);
  std::string pair;
  if (f.has(row.designed / "tips") && f.at(row.designed / "tips").is_array()) {
    for (const auto& t : f.at(row.designed / "tips")) {
      if (t.is_string()) pair += (pair.empty() ? "" : ",") + t.get<std::string>();
    }
  }
  if (label.size() > 14) label = label.substr(0, 13) + ".";
  return pair.empty() ? label : label + " " + pair;
}

std::string table(Page& page, const std::vector<StabilityRow>& rows) {
  std::string html =
      "<table><tr><th>object</th><th>pair</th><th class=\"n\">designed " + math("min<sub>n</sub>") +
      ", N</th><th class=\"n\">flat " + math("min<sub>n</sub>") +
      ", N</th><th class=\"n\">cap, N</th><th>designed holds more</th><th class=\"n\">designed hold fraction</th>"
      "<th class=\"n\">flat hold fraction</th><th class=\"n\">designed " +
      math("p<sub>10</sub>") + ", N</th><th class=\"n\">flat " + math("p<sub>10</sub>") +
      ", N</th><th class=\"n\">samples</th><th class=\"n\">threshold, N</th></tr>\n";
  for (const StabilityRow& row : rows) {
    const JsonFile& f = *row.plan;
    const Ptr ds = row.designed / "stability";
    const Ptr fs = row.flat / "stability";
    const Ptr dr = row.designed / "robustness";
    const Ptr fr = row.flat / "robustness";
    const double designed = value_or_nan(f, ds / "min_n");
    const double flat = value_or_nan(f, fs / "min_n");
    const std::string more = std::isnan(designed) || std::isnan(flat) ? "&ndash;" : (designed > flat ? "yes" : "no");
    const Ptr cap = is_number(f, ds / "model" / "cap_n") ? ds / "model" / "cap_n" : fs / "model" / "cap_n";
    const Ptr samples = is_number(f, dr / "samples") ? dr / "samples" : fr / "samples";
    const Ptr threshold = is_number(f, dr / "threshold_n") ? dr / "threshold_n" : fr / "threshold_n";
    html += "<tr><td>" + object_html(page, f) + "</td><td>" + pair_html(page, f, row.designed) + "</td>" +
            cell(page, f, ds / "min_n", 2) + cell(page, f, fs / "min_n", 2) + cell(page, f, cap, 1) + "<td>" + more +
            "</td>" + cell(page, f, dr / "hold_fraction", 3) + cell(page, f, fr / "hold_fraction", 3) +
            cell(page, f, dr / "p10_min_n", 2) + cell(page, f, fr / "p10_min_n", 2) + cell(page, f, samples, 0) +
            cell(page, f, threshold, 1) + "</tr>\n";
  }
  return html + "</table>\n";
}

/// Bar values of both series at `key` under each row's designed and flat block.
BarChart chart_of(const std::vector<StabilityRow>& rows, const std::string& block, const std::string& key) {
  BarChart chart;
  chart.series = {"designed", "flat"};
  chart.values.assign(2, {});
  for (const StabilityRow& row : rows) {
    chart.groups.push_back(group_label(row));
    chart.values[0].push_back(value_or_nan(*row.plan, row.designed / block / key));
    chart.values[1].push_back(value_or_nan(*row.plan, row.flat / block / key));
  }
  return chart;
}

bool has_values(const BarChart& chart) {
  for (const auto& series : chart.values) {
    if (std::any_of(series.begin(), series.end(), [](double v) { return !std::isnan(v); })) return true;
  }
  return false;
}

/// The distinct pull caps of the rows (normally one: the same --pull-cap for every plan).
std::vector<double> caps(const std::vector<StabilityRow>& rows) {
  std::vector<double> out;
  for (const StabilityRow& row : rows) {
    for (const Ptr& block : {row.designed, row.flat}) {
      const Ptr p = block / "stability" / "model" / "cap_n";
      if (!is_number(*row.plan, p)) continue;
      const double cap = row.plan->number(p);
      if (std::find(out.begin(), out.end(), cap) == out.end()) out.push_back(cap);
    }
  }
  return out;
}

/// The chart as img/<stem>_<n>.png with its caption, or nothing when it has no value to draw.
std::string chart_figure(Page& page, const BarChart& chart, const std::string& stem, int width,
                         const std::string& caption) {
  if (!has_values(chart)) return {};
  const std::filesystem::path file = page.img_dir / (stem + "_" + std::to_string(page.images.size()) + ".png");
  write_bar_chart_png(file, chart, width, 300);
  return page.image(file, chart.title, caption);
}

std::string charts(Page& page, const std::vector<StabilityRow>& rows) {
  const int width = std::max(420, 110 * static_cast<int>(rows.size()) + 90);
  std::string html = "<div class=\"gallery\">";
  BarChart stability = chart_of(rows, "stability", "min_n");
  stability.title = "Stability (smallest pull that breaks the grasp), designed vs flat";
  stability.y_label = "min pull over +-X, +-Z, N";
  for (const double cap : caps(rows)) stability.lines.push_back({cap, "cap"});
  html += chart_figure(page, stability, "stability", width,
                       "Stability per object and pair " + ref("(Fig. 13)") +
                           ": the designed pair's and the flat baseline's min pull (values of the table above); "
                           "the dashed line is the pull cap; no bar: no grasp.");
  BarChart hold = chart_of(rows, "robustness", "hold_fraction");
  hold.title = "Perturbed executions that still hold, designed vs flat";
  hold.y_label = "hold fraction";
  hold.y_max = 1;
  html += chart_figure(page, hold, "robustness", width,
                       "Robustness " + ref("(Fig. 14)") +
                           ": the share of perturbed executions whose stability stays at or above the threshold "
                           "(values of the table above).");
  return html + "</div>\n";
}

}  // namespace

std::string stability_section(Page& page, const std::vector<JsonFile>& plans) {
  // No plan file: the verification section's note already says so.
  if (plans.empty()) return note("No verification run, so no pull test.");
  std::vector<StabilityRow> rows;
  for (const JsonFile& plan : plans) {
    for (const StabilityRow& row : stability_rows(plan)) rows.push_back(row);
  }
  const bool tested = std::any_of(rows.begin(), rows.end(), [](const StabilityRow& r) {
    return r.plan->has(r.designed / "stability") || r.plan->has(r.flat / "stability");
  });
  if (!tested) {
    page.notes.push_back("no pull test");
    return note(
        "No pull test in the verification files (run <code>tipforge plan</code> without "
        "<code>--no-stability</code>).");
  }
  std::string html = "<p>The simulated pull test " + ref("(Figs. 12–14, docs/stability.md)") +
                     " of every planned grasp: the smallest force through the centre of mass along " +
                     math("&plusmn;X<sup>F</sup>, &plusmn;Z<sup>F</sup>") +
                     " that breaks it, capped at the dynamometer's limit, for each designed pair against the flat "
                     "baseline on the same object; then the share of perturbed executions (gripper pose moved "
                     "and turned at random) whose stability stays at or above the threshold. A dash: no grasp "
                     "(infeasible) or no pull test.</p>\n";
  html += table(page, rows);
  html += charts(page, rows);
  return html;
}

}  // namespace tipforge::report_detail
