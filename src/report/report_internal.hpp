#pragma once
// Private to the report module: the page under construction, JSON access that names the file and
// pointer in every error, and the section writers (report_sections.cpp, report_verification.cpp).

#include "tipforge/report/report_page.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace tipforge::report_detail {

/// A JSON pointer under construction: Ptr{} / "tips" / 0 / "name" is "/tips/0/name".
struct Ptr {
  std::string text;  ///< the pointer, RFC 6901 ("" is the whole document)
  [[nodiscard]] Ptr operator/(const std::string& key) const;
  [[nodiscard]] Ptr operator/(const char* key) const { return *this / std::string(key); }
  [[nodiscard]] Ptr operator/(std::size_t index) const;
  [[nodiscard]] Ptr operator/(int index) const { return *this / static_cast<std::size_t>(index); }
};

/// A stage file: its name relative to the design folder (as data-src names it) and its contents.
struct JsonFile {
  std::string name;              ///< e.g. "design.json", "residuals/residuals.json"
  std::filesystem::path path;    ///< full path, for messages
  nlohmann::json doc;            ///< parsed contents
  std::filesystem::path origin;  ///< where a copied file came from (plan files outside the folder), else empty

  /// The value at `ptr`. \throws InvalidInput naming the file and pointer when absent
  [[nodiscard]] const nlohmann::json& at(const Ptr& ptr) const;
  /// Whether `ptr` exists.
  [[nodiscard]] bool has(const Ptr& ptr) const;
  /// The number at `ptr`. \throws InvalidInput when absent or not a number
  [[nodiscard]] double number(const Ptr& ptr) const;
  /// The string at `ptr`. \throws InvalidInput when absent or not a string
  [[nodiscard]] std::string string(const Ptr& ptr) const;
  /// The length of the array at `ptr`. \throws InvalidInput when absent or not an array
  [[nodiscard]] std::size_t size(const Ptr& ptr) const;
};

/// Reads and parses dir/name. \throws IoError (unreadable), InvalidInput (not a JSON object)
[[nodiscard]] JsonFile load_json_file(const std::filesystem::path& dir, const std::string& name);

/// The page under construction: where pictures go, and the printers that tag every value with its
/// data-src (file#pointer).
struct Page {
  std::filesystem::path dir;      ///< design folder
  std::filesystem::path out_dir;  ///< dir/report
  std::filesystem::path img_dir;  ///< dir/report/img
  ReportOptions options;
  std::vector<std::filesystem::path> images;  ///< pictures shown, in order
  std::vector<std::string> notes;             ///< missing inputs the page mentions
  std::size_t numbers = 0;                    ///< numbers printed

  [[nodiscard]] std::string src(const JsonFile& file, const Ptr& ptr) const;
  /// The number at ptr with `decimals` digits after the point.
  std::string fixed(const JsonFile& file, const Ptr& ptr, int decimals);
  /// The number at ptr with `significant` significant digits (%g).
  std::string general(const JsonFile& file, const Ptr& ptr, int significant = 6);
  /// The integer at ptr.
  std::string integer(const JsonFile& file, const Ptr& ptr);
  /// The string at ptr, escaped.
  std::string text(const JsonFile& file, const Ptr& ptr);
  /// The string at ptr as <code> (identifiers, file names).
  std::string code(const JsonFile& file, const Ptr& ptr);
  /// The boolean at ptr shown as `yes` or `no` text.
  std::string flag(const JsonFile& file, const Ptr& ptr, const std::string& yes = "yes", const std::string& no = "no");
  /// The boolean at ptr as neutral text (no pass/fail colour).
  std::string choice(const JsonFile& file, const Ptr& ptr, const std::string& yes, const std::string& no);
  /// "(x, y, z)" of the 3-array at ptr, %g with `significant` digits.
  std::string vector3(const JsonFile& file, const Ptr& ptr, int significant = 6);
  /// "(x, y, z)" of the 3-array at ptr with `decimals` digits after the point.
  std::string vector3_fixed(const JsonFile& file, const Ptr& ptr, int decimals);
  /// <figure> of a picture already written to img_dir / name; records it.
  std::string image(const std::filesystem::path& file, const std::string& alt, const std::string& caption);
};

/// HTML-escapes text (&, <, >, ", ').
[[nodiscard]] std::string escape_html(const std::string& text);
/// printf %.*f.
[[nodiscard]] std::string format_fixed(double value, int decimals);
/// printf %.*g.
[[nodiscard]] std::string format_general(double value, int significant);
/// <p class="note">…</p>.
[[nodiscard]] std::string note(const std::string& html);
/// A formula whose digits are notation, not data (e.g. "h/2"); `html` is inserted as is.
[[nodiscard]] std::string math(const std::string& html);
/// A figure or equation reference of the paper (digits allowed outside data-src).
[[nodiscard]] std::string ref(const std::string& text);

std::string summary_section(Page& page, const JsonFile& clusters, const JsonFile* design, const JsonFile* solids);
std::string job_section(Page& page, const JsonFile& clusters, const JsonFile* design);
std::string elbow_section(Page& page, const JsonFile& clusters);
std::string primitives_section(Page& page, const JsonFile& clusters, const JsonFile* design);
std::string surfaces_section(Page& page, const JsonFile& clusters, const JsonFile* design, const JsonFile* residuals);
std::string solids_section(Page& page, const JsonFile* solids);

/// The verification files: options.plan_files, else dir/plan.json when present. Files outside the
/// design folder are copied into dir/report/ so data-src can name them relative to the folder.
[[nodiscard]] std::vector<JsonFile> load_plan_files(Page& page, const std::vector<std::filesystem::path>& plan_files);
std::string verification_section(Page& page, const std::vector<JsonFile>& plans, const JsonFile* design);
/// Paper Figs. 13–14 over every plan file: per object and designed pair, stability (min_n) against
/// the flat baseline's with the pull cap as a line, and the robustness hold fractions; a note when
/// no plan has a pull test.
std::string stability_section(Page& page, const std::vector<JsonFile>& plans);

}  // namespace tipforge::report_detail
