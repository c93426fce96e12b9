#include "tipforge/report/report_page.hpp"
#include "expect_error.hpp"

#include "html_scan.hpp"
#include "test_support.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/pipeline/design_stage.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace tipforge {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the bundled Baxter example (cluster, fit, solid: a few seconds) into dir.
void design_example(const std::filesystem::path& dir) {
  DesignStageOptions options;
  options.templates_dir = testing::source_dir() / "templates";
  options.cluster.threads = 1;
  (void)run_design(load_job(testing::source_dir() / "examples" / "baxter" / "job.yaml"), dir, options);
}

ReportOptions report_options() {
  ReportOptions options;
  options.templates_dir = testing::source_dir() / "templates";
  return options;
}

/// Every src= and href= of the page is a relative file inside the report folder (or an anchor).
void expect_local_assets(const std::string& html, const std::filesystem::path& report_dir) {
  std::size_t local = 0;
  for (const testing::HtmlElement& e : testing::html_elements(html)) {
    for (const char* attr : {"src", "href"}) {
      const auto it = e.attrs.find(attr);
      if (it == e.attrs.end()) continue;
      const std::string& url = it->second;
      if (!url.empty() && url.front() == '#') continue;
      EXPECT_EQ(url.find(':'), std::string::npos) << "not a relative URL: " << url;
      EXPECT_NE(url.substr(0, 2), "//") << url;
      EXPECT_NE(url.substr(0, 3), "../") << "outside the report folder: " << url;
      EXPECT_TRUE(std::filesystem::is_regular_file(report_dir / url)) << "missing asset " << url;
      ++local;
    }
  }
  EXPECT_GT(local, 20u);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

/// No digit in the page's text outside data-src elements, code, notation and paper references.
void expect_no_stray_digits(const std::string& html) {
  const std::string rest = testing::text_outside_sources(html);
  const std::size_t digit = rest.find_first_of("0123456789");
  EXPECT_EQ(digit, std::string::npos) << "digit outside a data-src element: ..."
                                      << rest.substr(digit > 60 ? digit - 60 : 0, 120) << "...";
}

/// Pixels of a PNG that are exactly the colour `rgb` (0xRRGGBB).
std::size_t count_colour(const std::filesystem::path& png, std::uint32_t rgb) {
  cairo_surface_t* image = cairo_image_surface_create_from_png(png.string().c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS) << png;
  std::size_t n = 0;
  if (cairo_surface_status(image) == CAIRO_STATUS_SUCCESS) {
    const unsigned char* data = cairo_image_surface_get_data(image);
    const int stride = cairo_image_surface_get_stride(image);
    for (int y = 0; y < cairo_image_surface_get_height(image); ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < cairo_image_surface_get_width(image); ++x) n += (row[x] & 0xffffffu) == rgb ? 1 : 0;
    }
  }
  cairo_surface_destroy(image);
  return n;
}

TEST(ReportPage, SurfaceMapsShowThePrintedPadAndItsSupport) {
  const auto dir = testing::fresh_temp_dir();
  design_example(dir);
  const ReportOptions options = report_options();
  (void)write_report(dir, options);
  const nlohmann::json design = nlohmann::json::parse(slurp(dir / "design.json"));
  // The pad's pixels (15 × 20 mm at the page's scale); grey (160, 160, 160) where S is not drawn.
  const double pad_pixels = std::round(15 * options.pixels_per_mm) * std::round(20 * options.pixels_per_mm);
  const std::uint32_t grey = 0xa0a0a0u;
  for (const nlohmann::json& tip : design["tips"]) {
    const std::string name = tip["name"].get<std::string>();
    const auto printed = dir / "report" / "img" / ("surface_" + name + ".png");
    const auto support = dir / "report" / "img" / ("support_" + name + ".png");
    ASSERT_TRUE(std::filesystem::is_regular_file(support)) << support;
    // The printed pad is defined everywhere (the labels' anti-aliasing gives a pixel or two of that
    // grey in both pictures); S is drawn only on the support.
    const std::size_t outside_pad = count_colour(printed, grey);
    EXPECT_LT(outside_pad, 20u) << name;
    const double unsupported = static_cast<double>(count_colour(support, grey) - outside_pad) / pad_pixels;
    EXPECT_NEAR(unsupported, 1.0 - tip["support"]["fraction"].get<double>(), 0.05) << name;
  }
  const std::string html = slurp(dir / "report" / "index.html");
  EXPECT_NE(html.find("data-src=\"design.json#/tips/0/support/fraction\""), std::string::npos);
  EXPECT_NE(html.find("data-src=\"design.json#/tips/2/printed_pad/plateau_fraction\""), std::string::npos);
}

TEST(ReportPage, ExampleDesignEveryNumberFromItsJson) {
  const auto dir = testing::fresh_temp_dir();
  design_example(dir);
  const ReportResult result = write_report(dir, report_options());
  ASSERT_TRUE(std::filesystem::is_regular_file(result.index_html));
  EXPECT_EQ(result.index_html, dir / "report" / "index.html");
  const std::vector<std::string> expected_sections = {"summary",  "job",    "elbow",        "primitives",
                                                      "surfaces", "solids", "verification", "stability"};
  EXPECT_EQ(result.sections, expected_sections);
  const std::string html = slurp(result.index_html);

  // Pictures: elbow, 12 contact areas, 3 surfaces, 12 designed + 12 flat residual maps, 4 solids.
  EXPECT_GE(result.images.size(), 40u);
  for (const auto& image : result.images) {
    EXPECT_EQ(image.parent_path(), dir / "report" / "img");
    ASSERT_TRUE(std::filesystem::is_regular_file(image)) << image;
    if (image.extension() == ".png") {
      EXPECT_EQ(slurp(image).substr(1, 3), "PNG") << image;
    }
  }
  expect_local_assets(html, dir / "report");

  // Every value carries its source and matches it.
  const testing::DataSourceCheck check = testing::check_data_sources(html, dir);
  for (const std::string& m : check.mismatches) ADD_FAILURE() << m;
  EXPECT_EQ(check.numbers, result.numbers);
  EXPECT_GT(check.numbers, 300u);
  EXPECT_GT(check.strings, 50u);
  EXPECT_GT(check.booleans, 40u);
  // The brief's example: a residual RMS of design.json.
  EXPECT_NE(html.find("data-src=\"design.json#/tips/0/residual/2/rms_mm\""), std::string::npos);
  EXPECT_NE(html.find("data-src=\"solids.json#/tips/0/volume_mm3\""), std::string::npos);
  EXPECT_NE(html.find("data-src=\"clusters.json#/K\""), std::string::npos);

  // No number is typed into the page by hand: outside data-src, code, notation and references no
  // digit appears.
  expect_no_stray_digits(html);

  // No plan in the folder: the verification section says so.
  EXPECT_NE(html.find("No verification run"), std::string::npos);
  EXPECT_NE(std::find(result.notes.begin(), result.notes.end(), "no verification run"), result.notes.end());

  // Rewriting is idempotent and removes pictures the page no longer shows.
  const auto stale = dir / "report" / "img" / "stale.png";
  { std::ofstream(stale) << "x"; }
  const ReportResult again = write_report(dir, report_options());
  EXPECT_EQ(again.numbers, result.numbers);
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_EQ(slurp(again.index_html), html);
}

// A verification file in the layout of `tipforge plan` (src/plan/verify.cpp): the first pair's
// block at the top level, the flat baseline under "flat", further pairs under "other_pairs"; each
// block has feasible, grasp (null when none), cost_mm2, fingers[] and a search trace whose lines
// also carry c1, c2. The contacts are the job's box grasp (clusters.json); the metrics are
// arbitrary test values.
std::string plan_fixture(const nlohmann::json& box_grasp) {
  const auto finger = [](int index, const std::string& tip) {
    return nlohmann::json{{"finger", index},
                          {"tip", tip},
                          {"residual_rms_mm", 0.6931},
                          {"residual_max_mm", 2.5},
                          {"contact_fraction", 0.4213},
                          {"penetration_mm", 0.125},
                          {"contact", {0, 0, 0}},
                          {"normal", {0, 0, 1}}};
  };
  const auto block = [&](const std::string& a, const std::string& b) {
    return nlohmann::json{
        {"tips", {a, b}},
        {"feasible", true},
        {"reason", ""},
        {"grasp",
         {{"c1", box_grasp["c1"]},
          {"c2", box_grasp["c2"]},
          {"n1", box_grasp["n1"]},
          {"n2", box_grasp["n2"]},
          {"t", box_grasp["t"]},
          {"width_mm", box_grasp["width_mm"]}}},
        {"cost_mm2", 0.3521},
        {"residual", {{"finger1", {{"tip", a}, {"rms_mm", 0.6931}, {"max_mm", 2.5}}}}},
        {"contact_fraction", {{"finger1", 0.4213}, {"finger2", 0.4213}, {"mean", 0.4213}}},
        {"fingers", {finger(1, a), finger(2, b)}},
        {"collision", {{"checked", true}, {"collides", false}, {"piece", ""}}},
        {"search",
         {{"centres", {{0, 0, 0}}},
          {"levels", {{{"level", 1}, {"points", {{{"c1", {0, 0, 0}}, {"c2", {1, 0, 0}}, {"reachable", true}}}}}}}}}};
  };
  nlohmann::json plan = block("I", "I");
  plan["schema"] = "tipforge.plan/1";
  plan["pair"] = "I,I";
  plan["object"] = {{"path", "box"}, {"unit", "mm"}, {"scale_to_mm", 1.0}};
  plan["flat"] = {{"tips", {"flat", "flat"}},
                  {"feasible", false},
                  {"reason", "no antipodal pair"},
                  {"grasp", nullptr},
                  {"cost_mm2", nullptr}};
  nlohmann::json other = block("II", "II");
  other["pair"] = "II,II";
  plan["other_pairs"] = {other};
  return plan.dump(2);
}

TEST(ReportPage, VerificationFromAPlanFile) {
  const auto dir = testing::fresh_temp_dir();
  design_example(dir);
  const nlohmann::json clusters = nlohmann::json::parse(slurp(dir / "clusters.json"));
  const auto outside = dir.parent_path() / (dir.filename().string() + ".plan");
  std::filesystem::remove_all(outside);
  std::filesystem::create_directories(outside);
  { std::ofstream(outside / "plan.json") << plan_fixture(clusters["grasps"][0]); }
  ReportOptions options = report_options();
  options.plan_files = {outside / "plan.json"};
  const ReportResult result = write_report(dir, options);
  const std::string html = slurp(result.index_html);
  EXPECT_EQ(html.find("No verification run"), std::string::npos);
  // Copied beside the page, and named relative to the folder.
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "report" / "plan_0.json"));
  EXPECT_NE(html.find("data-src=\"report/plan_0.json#/fingers/1/contact_fraction\""), std::string::npos);
  EXPECT_NE(html.find("data-src=\"report/plan_0.json#/other_pairs/0/fingers/0/residual_rms_mm\""), std::string::npos);
  EXPECT_NE(html.find("data-src=\"report/plan_0.json#/flat/feasible\""), std::string::npos);
  EXPECT_NE(html.find("no antipodal pair"), std::string::npos);
  EXPECT_EQ(html.find("/search/levels"), std::string::npos) << "the search trace is not a planned grasp";
  // One picture per feasible grasp on the box.
  std::size_t grasp_pictures = 0;
  for (const auto& image : result.images) grasp_pictures += image.filename().string().rfind("grasp_", 0) == 0 ? 1 : 0;
  EXPECT_EQ(grasp_pictures, 2u);
  // Fig. 11 charts: residual RMS and contact fraction, designed vs flat.
  std::size_t charts = 0;
  for (const auto& image : result.images) charts += image.filename().string().rfind("compare_", 0) == 0 ? 1 : 0;
  EXPECT_EQ(charts, 2u);
  const testing::DataSourceCheck check = testing::check_data_sources(html, dir);
  for (const std::string& m : check.mismatches) ADD_FAILURE() << m;
  expect_local_assets(html, dir / "report");
  expect_no_stray_digits(html);

  // DIR/plan.json is the default.
  std::filesystem::copy_file(outside / "plan.json", dir / "plan.json");
  const ReportResult in_folder = write_report(dir, report_options());
  EXPECT_NE(slurp(in_folder.index_html).find("data-src=\"plan.json#/cost_mm2\""), std::string::npos);
  // A folder given as --plan stands for its plan.json.
  options.plan_files = {outside};
  EXPECT_NE(slurp(write_report(dir, options).index_html).find("report/plan_0.json#/cost_mm2"), std::string::npos);
  options.plan_files = {outside / "missing.json"};
  EXPECT_THROW_NAMING((void)write_report(dir, options), IoError, "missing.json", "no such file");
}

/// The pull test's blocks (docs/stability.md) as `tipforge plan` writes them; arbitrary test values.
nlohmann::json stability_block(double min_n, double cap) {
  return {{"model", {{"friction", 0.5}, {"grip_force_n", 20.0}, {"compliance_mm", 1.0}, {"cap_n", cap}}},
          {"pull_n", {{"+x", min_n}, {"-x", min_n + 1}, {"+y", cap}, {"-y", cap}, {"+z", cap}, {"-z", min_n + 2}}},
          {"unbounded", nlohmann::json::array()},
          {"infeasible", nlohmann::json::array()},
          {"min_n", min_n},
          {"min_all_n", min_n},
          {"contacts", {812, 790}}};
}

nlohmann::json robustness_block(double hold) {
  return {{"samples", 32},         {"sigma_mm", 1.0},     {"sigma_deg", 3.0},   {"threshold_n", 5.0},
          {"hold_fraction", hold}, {"mean_min_n", 12.25}, {"p10_min_n", 7.125}, {"min_n", {12.0, 12.5}}};
}

TEST(ReportPage, StabilityFigureDesignedAgainstFlat) {
  const auto dir = testing::fresh_temp_dir();
  design_example(dir);
  const nlohmann::json clusters = nlohmann::json::parse(slurp(dir / "clusters.json"));
  // Two objects: on the first the designed pairs hold more than flat, on the second less; the
  // second pair of the first object has no grasp (null blocks).
  nlohmann::json first = nlohmann::json::parse(plan_fixture(clusters["grasps"][0]));
  first["object"]["name"] = "box";
  first["stability"] = stability_block(21.4375, 30);
  first["robustness"] = robustness_block(0.9375);
  first["flat"]["stability"] = stability_block(3.5625, 30);
  first["flat"]["robustness"] = robustness_block(0.1875);
  first["other_pairs"][0]["stability"] = nullptr;
  first["other_pairs"][0]["robustness"] = nullptr;
  nlohmann::json second = first;
  second["object"]["name"] = "can";
  second["stability"] = stability_block(13.625, 30);
  second["flat"]["stability"] = stability_block(14.4375, 30);
  second.erase("other_pairs");
  std::filesystem::create_directories(dir / "box");
  std::filesystem::create_directories(dir / "can");
  { std::ofstream(dir / "box" / "plan.json") << first.dump(1); }
  { std::ofstream(dir / "can" / "plan.json") << second.dump(1); }
  ReportOptions options = report_options();
  options.plan_files = {dir / "box" / "plan.json", dir / "can" / "plan.json"};
  const ReportResult result = write_report(dir, options);
  const std::string html = slurp(result.index_html);
  ASSERT_NE(html.find("<section id=\"stability\">"), std::string::npos);
  const std::string section = html.substr(html.find("<section id=\"stability\">"));
  for (const char* src :
       {"box/plan.json#/stability/min_n", "box/plan.json#/flat/stability/min_n", "box/plan.json#/stability/model/cap_n",
        "box/plan.json#/robustness/hold_fraction", "box/plan.json#/flat/robustness/hold_fraction",
        "can/plan.json#/flat/stability/min_n", "box/plan.json#/object/name", "box/plan.json#/other_pairs/0/tips/0"}) {
    EXPECT_NE(section.find(std::string("data-src=\"") + src + "\""), std::string::npos) << src;
  }
  // Designed holds more on the box, less on the can.
  const std::size_t can_row = section.find("can/plan.json#/object/name");
  EXPECT_NE(section.substr(0, can_row).find("<td>yes</td>"), std::string::npos);
  EXPECT_NE(section.substr(can_row).find("<td>no</td>"), std::string::npos);
  // The two pictures: stability bars with the cap line, and the hold fractions.
  std::size_t pictures = 0;
  for (const auto& image : result.images) {
    const std::string name = image.filename().string();
    pictures += name.rfind("stability_", 0) == 0 || name.rfind("robustness_", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(pictures, 2u);
  const testing::DataSourceCheck check = testing::check_data_sources(html, dir);
  for (const std::string& m : check.mismatches) ADD_FAILURE() << m;
  expect_no_stray_digits(html);

  // Plans without a pull test: the section says so and draws nothing.
  first.erase("stability");
  first.erase("robustness");
  first["flat"].erase("stability");
  first["flat"].erase("robustness");
  first["other_pairs"][0].erase("stability");
  first["other_pairs"][0].erase("robustness");
  { std::ofstream(dir / "box" / "plan.json") << first.dump(1); }
  options.plan_files = {dir / "box" / "plan.json"};
  const std::string without = slurp(write_report(dir, options).index_html);
  EXPECT_NE(without.find("No pull test"), std::string::npos);
}

TEST(ReportPage, MissingStagesAreNotedAndBadFilesNamed) {
  const auto dir = testing::fresh_temp_dir();
  design_example(dir);
  // A folder after 'tipforge cluster' only.
  std::filesystem::remove(dir / "design.json");
  std::filesystem::remove(dir / "solids.json");
  std::filesystem::remove_all(dir / "residuals");
  const ReportResult result = write_report(dir, report_options());
  const std::string html = slurp(result.index_html);
  ReportOptions bad_templates = report_options();
  bad_templates.templates_dir = dir;  // no report/page.html there
  EXPECT_THROW_NAMING((void)write_report(dir, bad_templates), IoError, "page.html", "cannot open");
  EXPECT_NE(html.find("not fitted yet"), std::string::npos);
  EXPECT_NE(html.find("not built yet"), std::string::npos);
  EXPECT_EQ(result.notes.size(), 3u);
  const testing::DataSourceCheck check = testing::check_data_sources(html, dir);
  EXPECT_TRUE(check.mismatches.empty());
  EXPECT_GT(check.numbers, 50u);

  // Broken JSON: the message names the file.
  { std::ofstream(dir / "solids.json") << "{ \"tips\": [ "; }
  try {
    (void)write_report(dir, report_options());
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("solids.json"), std::string::npos) << e.what();
  }
  // A missing field: the message names the file and the JSON pointer.
  {
    std::ofstream(dir / "solids.json") << R"({"schema": "tipforge.solids/1", "job_hash": "", "inputs": [],
                                             "tips": [{"name": "I"}]})";
  }
  try {
    (void)write_report(dir, report_options());
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("solids.json: tips[0].stl"), std::string::npos) << e.what();
  }
  std::filesystem::remove(dir / "solids.json");
  std::filesystem::remove(dir / "clusters.json");
  EXPECT_THROW_NAMING((void)write_report(dir, report_options()), IoError, "clusters.json", "cannot open");
  EXPECT_THROW_NAMING((void)write_report(dir / "nowhere", report_options()), IoError, "nowhere", "not a folder");
}

// --- In a real browser -----------------------------------------------------------------------

const char* chromium_path() {
  return "/usr/bin/chromium";
}

struct BrowserRun {
  int status = -1;
  std::string out;
  std::string err;
};

/// Runs headless Chromium with a fresh profile on the page; `mode` is e.g. "--dump-dom".
BrowserRun run_chromium(const std::filesystem::path& page, const std::filesystem::path& work, const std::string& mode) {
  static int run = 0;
  const auto profile = work / ("profile_" + std::to_string(run));
  const auto out = work / ("out_" + std::to_string(run) + ".txt");
  const auto err = work / ("err_" + std::to_string(run) + ".txt");
  ++run;
  std::filesystem::create_directories(profile);
  const std::string command =
      "timeout 150 " + std::string(chromium_path()) +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --enable-logging=stderr --v=0 --virtual-time-budget=10000"
      " --user-data-dir='" +
      profile.string() + "' " + mode + " 'file://" + std::filesystem::absolute(page).string() + "' > '" + out.string() +
      "' 2> '" + err.string() + "'";
  BrowserRun result;
  result.status = std::system(command.c_str());
  result.out = slurp(out);
  result.err = slurp(err);
  return result;
}

TEST(ReportPage, RendersInHeadlessChromium) {
  if (!std::filesystem::exists(chromium_path())) {
    GTEST_SKIP() << chromium_path() << " is absent (apt-get install chromium): browser test skipped";
  }
  const auto dir = testing::fresh_temp_dir();
  design_example(dir);
  ReportOptions options = report_options();
  options.image_check_script = true;
  const ReportResult result = write_report(dir, options);
  const auto work = dir / "browser";
  std::filesystem::create_directories(work);

  // The DOM after load: every picture decoded, no script error, every number still matches.
  const BrowserRun dom = run_chromium(result.index_html, work, "--dump-dom");
  ASSERT_EQ(dom.status, 0) << dom.err.substr(0, 2000);
  const std::vector<testing::HtmlElement> elements = testing::html_elements(dom.out);
  const testing::HtmlElement* body = nullptr;
  std::size_t images = 0;
  for (const auto& e : elements) {
    if (e.tag == "body") body = &e;
    if (e.tag != "img") continue;
    ++images;
    const auto loaded = e.attrs.find("data-loaded");
    ASSERT_NE(loaded, e.attrs.end()) << "image " << e.attrs.at("src") << " not checked";
    EXPECT_EQ(loaded->second, "yes") << "image did not load: " << e.attrs.at("src");
  }
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->attrs.count("data-checked"), 1u) << "the load handler did not run";
  EXPECT_EQ(body->attrs.count("data-script-errors"), 0u) << body->attrs.at("data-script-errors");
  EXPECT_EQ(images, result.images.size());
  if (body->attrs.count("data-images-ok") != 0) {
    EXPECT_EQ(body->attrs.at("data-images-ok"), std::to_string(result.images.size()));
    EXPECT_EQ(body->attrs.at("data-images-total"), std::to_string(result.images.size()));
  }
  EXPECT_EQ(dom.err.find("Uncaught"), std::string::npos);
  EXPECT_EQ(dom.err.find("ERR_FILE_NOT_FOUND"), std::string::npos);
  const testing::DataSourceCheck check = testing::check_data_sources(dom.out, dir);
  for (const std::string& m : check.mismatches) ADD_FAILURE() << m;
  EXPECT_EQ(check.numbers, result.numbers);

  // A screenshot that is not blank.
  const auto png = work / "page.png";
  const BrowserRun shot =
      run_chromium(result.index_html, work, "--screenshot='" + png.string() + "' --window-size=1280,2000");
  ASSERT_EQ(shot.status, 0) << shot.err.substr(0, 2000);
  EXPECT_EQ(shot.err.find("Uncaught"), std::string::npos);
  EXPECT_EQ(shot.err.find("ERR_FILE_NOT_FOUND"), std::string::npos);
  cairo_surface_t* image = cairo_image_surface_create_from_png(png.string().c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS) << "screenshot " << png << " is not a PNG";
  const int width = cairo_image_surface_get_width(image);
  const int height = cairo_image_surface_get_height(image);
  EXPECT_EQ(width, 1280);
  EXPECT_EQ(height, 2000);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  std::set<std::uint32_t> colours;
  std::size_t non_white = 0;
  for (int y = 0; y < height; y += 2) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; x += 2) {
      colours.insert(row[x] & 0xffffffu);
      if ((row[x] & 0xffffffu) != 0xffffffu) ++non_white;
    }
  }
  cairo_surface_destroy(image);
  EXPECT_GT(colours.size(), 50u) << "the screenshot is (nearly) one colour";
  EXPECT_GT(non_white, static_cast<std::size_t>(width * height / 4 / 20)) << "the screenshot is mostly blank";
}

}  // namespace
}  // namespace tipforge
