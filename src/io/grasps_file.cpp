// read_grasps_file: CSV and JSON grasp rows (docs/job-file.md, "Grasp files").
//
// Both readers turn the file into the same plain rows (column name → number, plus a label and where
// the row stands); one function then makes a GraspSpec of a row, so CSV and JSON share every check
// and message after parsing.

#include "tipforge/io/grasps_file.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/text_match.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// Largest grasp file read (4 MiB, like a job file): 250 rows of 16 numbers need 50 kB.
constexpr std::uintmax_t max_grasps_file_bytes = std::uintmax_t{4} << 20;

const std::vector<std::string> contact_columns = {"c1x", "c1y", "c1z", "c2x", "c2y", "c2z", "tx", "ty", "tz"};

std::vector<std::string> pose_columns(int rows) {
  std::vector<std::string> names;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 4; ++c) names.push_back("m" + std::to_string(r) + std::to_string(c));
  }
  return names;
}

/// One row as read, before any geometry: numbers by column name.
struct RawRow {
  std::string where;  ///< "file:line: row N" (CSV) or "file: grasps[N]" (JSON)
  int line = 0;       ///< 1-based line (CSV), 0 for JSON
  std::map<std::string, double> values;
  std::string label;
};

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& message) {
  throw InvalidInput(where + (field.empty() ? "" : ": " + field) + ": " + message);
}

/// The number a field's text holds, or nullopt when it is not one finite number.
std::optional<double> parse_finite(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// ---- CSV ----------------------------------------------------------------------------------

/// Splits one CSV line at commas; fields may be quoted with `"` (a doubled `""` is a quote).
std::vector<std::string> split_csv(const std::string& line, const std::string& where) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"' && trim(field).empty()) {
      quoted = was_quoted = true;
      field.clear();
    } else if (ch == ',') {
      fields.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += ch;
    }
  }
  if (quoted) fail(where, "", "a quoted field is not closed (expected a closing '\"' on the same line)");
  fields.push_back(was_quoted ? field : trim(field));
  return fields;
}

/// Which row shape a header names: contacts or a pose (with or without its last row).
enum class RowKind { contacts, pose };

std::vector<std::string> known_columns() {
  std::vector<std::string> names = contact_columns;
  for (const std::string& name : pose_columns(4)) names.push_back(name);
  names.emplace_back("width");
  names.emplace_back("label");
  return names;
}

RowKind check_header(const std::vector<std::string>& header, const std::string& where) {
  const std::vector<std::string> known = known_columns();
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& name = header[i];
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      fail(where, "column " + std::to_string(i + 1),
           "unknown column '" + name + "'" + suggestion(name, known) +
               " (expected c1x c1y c1z c2x c2y c2z tx ty tz, or m00 ... m23 [m30 ... m33] [width]; label optional)");
    }
    if (std::find(header.begin(), header.begin() + static_cast<std::ptrdiff_t>(i), name) !=
        header.begin() + static_cast<std::ptrdiff_t>(i)) {
      fail(where, "column " + std::to_string(i + 1), "column '" + name + "' is given twice");
    }
  }
  const auto has = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) != header.end();
  };
  const bool contacts = std::any_of(contact_columns.begin(), contact_columns.end(), has);
  const std::vector<std::string> pose = pose_columns(3);
  const bool poses = std::any_of(pose.begin(), pose.end(), has) || has("width");
  if (contacts && poses) fail(where, "header", "mixes contact columns (c1x, ...) and pose columns (m00, ..., width)");
  if (!contacts && !poses)
    fail(where, "header", "names no contact columns (c1x ... tz) and no pose columns (m00 ... m23)");
  for (const std::string& name : contacts ? contact_columns : pose) {
    if (!has(name)) fail(where, "header", "missing column '" + name + "'");
  }
  if (!contacts) {
    const std::vector<std::string> last = {"m30", "m31", "m32", "m33"};
    const auto given = std::count_if(last.begin(), last.end(), has);
    if (given != 0 && given != 4)
      fail(where, "header", "gives part of the pose's last row (expected all of m30 ... m33 or none)");
  }
  return contacts ? RowKind::contacts : RowKind::pose;
}

std::vector<RawRow> read_csv_rows(const fs::path& path, const std::string& text) {
  std::vector<RawRow> rows;
  std::vector<std::string> header;
  std::size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const std::string where = path.string() + ":" + std::to_string(line_number);
    std::vector<std::string> fields = split_csv(line, where);
    if (header.empty()) {
      (void)check_header(fields, where);
      header = std::move(fields);
      continue;
    }
    RawRow row;
    row.line = line_number;
    row.where = where + ": row " + std::to_string(rows.size() + 1);
    if (fields.size() != header.size()) {
      fail(row.where, "",
           "has " + std::to_string(fields.size()) + " fields, the header names " + std::to_string(header.size()) +
               " columns");
    }
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == "label") {
        row.label = fields[i];
        continue;
      }
      const std::optional<double> value = parse_finite(fields[i]);
      if (!value) fail(row.where, header[i], "expected a finite number, got '" + fields[i] + "'");
      row.values[header[i]] = *value;
    }
    if (rows.size() == static_cast<std::size_t>(max_grasps_file_rows)) {
      fail(row.where, "",
           "more than " + std::to_string(max_grasps_file_rows) + " rows (a job takes at most that many grasps in all)");
    }
    rows.push_back(std::move(row));
  }
  if (header.empty()) fail(path.string(), "", "no header line (expected column names, e.g. c1x,c1y,c1z,...)");
  return rows;
}

// ---- JSON ---------------------------------------------------------------------------------

std::string describe(const json& value) {
  if (value.is_string()) return "'" + value.get<std::string>() + "'";
  if (value.is_array()) return "a list of " + std::to_string(value.size());
  if (value.is_object()) return "an object";
  return value.dump();
}

double json_number(const json& value, const std::string& where, const std::string& field) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    fail(where, field, "expected a finite number, got " + describe(value));
  }
  return value.get<double>();
}

void read_json_vector(const json& value, const std::string& where, const std::string& key, RawRow& row,
                      const std::string& prefix) {
  if (!value.is_array() || value.size() != 3) fail(where, key, "expected [x, y, z], got " + describe(value));
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    row.values[prefix + axes[i]] = json_number(value[i], where, key + "[" + std::to_string(i) + "]");
  }
}

/// "pose": 4 or 3 rows of 4 numbers, or 16 numbers row-major.
void read_json_pose(const json& value, const std::string& where, RawRow& row) {
  const std::string expected = "expected a 4x4 (or 3x4) matrix as rows [[m00, m01, m02, m03], ...] or 16 numbers";
  if (!value.is_array()) fail(where, "pose", expected + ", got " + describe(value));
  if (value.size() == 16) {
    for (int k = 0; k < 16; ++k) {
      row.values["m" + std::to_string(k / 4) + std::to_string(k % 4)] =
          json_number(value[k], where, "pose[" + std::to_string(k) + "]");
    }
    return;
  }
  if (value.size() != 3 && value.size() != 4) fail(where, "pose", expected + ", got " + describe(value));
  for (std::size_t r = 0; r < value.size(); ++r) {
    const std::string field = "pose[" + std::to_string(r) + "]";
    if (!value[r].is_array() || value[r].size() != 4)
      fail(where, field, "expected a row of 4 numbers, got " + describe(value[r]));
    for (std::size_t c = 0; c < 4; ++c) {
      row.values["m" + std::to_string(r) + std::to_string(c)] =
          json_number(value[r][c], where, field + "[" + std::to_string(c) + "]");
    }
  }
}

RawRow read_json_row(const json& item, const std::string& where) {
  if (!item.is_object()) fail(where, "", "expected an object {c1, c2, t} or {pose, width}, got " + describe(item));
  const std::vector<std::string> keys = {"c1", "c2", "t", "pose", "width", "label"};
  for (const auto& [key, value] : item.items()) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      fail(where, key, "unknown key" + suggestion(key, keys) + " (allowed: c1, c2, t, label, or pose, width, label)");
    }
  }
  RawRow row;
  row.where = where;
  const bool pose = item.contains("pose") || item.contains("width");
  if (pose && (item.contains("c1") || item.contains("c2") || item.contains("t"))) {
    fail(where, "", "gives both contacts (c1, c2, t) and a pose (pose, width); expected one of them");
  }
  const std::vector<std::string> required =
      pose ? std::vector<std::string>{"pose"} : std::vector<std::string>{"c1", "c2", "t"};
  for (const std::string& key : required) {
    if (!item.contains(key)) fail(where, "", "missing key '" + key + "'");
  }
  if (pose) {
    read_json_pose(item["pose"], where, row);
    if (item.contains("width")) row.values["width"] = json_number(item["width"], where, "width");
  } else {
    read_json_vector(item["c1"], where, "c1", row, "c1");
    read_json_vector(item["c2"], where, "c2", row, "c2");
    read_json_vector(item["t"], where, "t", row, "t");
  }
  if (item.contains("label")) {
    if (!item["label"].is_string()) fail(where, "label", "expected a text, got " + describe(item["label"]));
    row.label = item["label"].get<std::string>();
  }
  return row;
}

/// The rows, and the file's own "unit" when it gives one.
std::pair<std::vector<RawRow>, std::string> read_json_rows(const fs::path& path, const std::string& text) {
  const std::string file = path.string();
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& error) {
    fail(file, "", std::string("not valid JSON: ") + error.what());
  }
  std::string unit;
  const json* list = &doc;
  if (doc.is_object()) {
    for (const auto& [key, value] : doc.items()) {
      if (key != "unit" && key != "grasps")
        fail(file, key, "unknown key" + suggestion(key, {"unit", "grasps"}) + " (allowed: unit, grasps)");
    }
    if (!doc.contains("grasps")) fail(file, "", "missing key 'grasps' (the list of grasp rows)");
    if (doc.contains("unit")) {
      if (!doc["unit"].is_string())
        fail(file, "unit", "expected m, cm, mm, in or a number as text, got " + describe(doc["unit"]));
      unit = doc["unit"].get<std::string>();
    }
    list = &doc["grasps"];
  }
  if (!list->is_array())
    fail(file, doc.is_object() ? "grasps" : "", "expected a list of grasp rows, got " + describe(*list));
  if (list->size() > static_cast<std::size_t>(max_grasps_file_rows)) {
    fail(file, "grasps",
         "holds " + std::to_string(list->size()) + " rows, more than " + std::to_string(max_grasps_file_rows) +
             " (a job takes at most that many grasps in all)");
  }
  std::vector<RawRow> rows;
  for (std::size_t i = 0; i < list->size(); ++i) {
    rows.push_back(read_json_row((*list)[i], file + ": grasps[" + std::to_string(i) + "]"));
  }
  return {std::move(rows), unit};
}

// ---- rows to grasps -----------------------------------------------------------------------

Eigen::Vector3d vector_of(const RawRow& row, const std::string& prefix) {
  return {row.values.at(prefix + "x"), row.values.at(prefix + "y"), row.values.at(prefix + "z")};
}

GraspSpec contact_grasp(const RawRow& row, double to_mesh) {
  GraspSpec g;
  g.c1 = vector_of(row, "c1") * to_mesh;
  g.c2 = vector_of(row, "c2") * to_mesh;
  g.t = vector_of(row, "t");
  if (!((g.c2 - g.c1).norm() > 0)) fail(row.where, "c2", "expected c2 different from c1, got the same point");
  if (!(g.t.norm() > 0)) fail(row.where, "t", "expected a non-zero direction, got [0, 0, 0]");
  if (!(g.t.normalized().cross((g.c2 - g.c1).normalized()).norm() > 1e-3)) {
    fail(row.where, "t", "expected a finger direction not parallel to the grasp axis c2 - c1");
  }
  return g;
}

GraspSpec pose_grasp(const RawRow& row, const PoseConvention& convention, double to_mesh) {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation(r, c) = row.values.at("m" + std::to_string(r) + std::to_string(c));
    translation[r] = row.values.at("m" + std::to_string(r) + "3");
  }
  if (row.values.count("m30") != 0) {
    const Eigen::Vector4d last(row.values.at("m30"), row.values.at("m31"), row.values.at("m32"), row.values.at("m33"));
    if ((last - Eigen::Vector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
      fail(row.where, "m30 ... m33", "expected the last row 0 0 0 1 of a rigid transform");
    }
  }
  const double error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(error <= 1e-3) || !(rotation.determinant() > 0)) {
    fail(
        row.where, "m00 ... m22",
        "expected a rotation (orthonormal, det +1; |R^T R - I| = " + format_number(error, 3, NumberStyle::significant) +
            ", det " + format_number(rotation.determinant(), 3, NumberStyle::significant) + ")");
  }
  const Eigen::Vector3d closing = rotation * convention.closing.normalized();
  const Eigen::Vector3d centre = rotation * convention.contact_centre + translation;
  GraspSpec g;
  g.t = rotation * convention.approach.normalized();
  if (const auto width = row.values.find("width"); width != row.values.end()) {
    if (!(width->second > 0))
      fail(row.where, "width",
           "expected a positive opening, got " + format_number(width->second, 6, NumberStyle::significant));
    g.c1 = (centre - 0.5 * width->second * closing) * to_mesh;
    g.c2 = (centre + 0.5 * width->second * closing) * to_mesh;
  } else {
    // Any two points of the closing line; snap_grasp casts the line onto the mesh.
    g.c1 = (centre - closing) * to_mesh;
    g.c2 = (centre + closing) * to_mesh;
    g.contacts_on_line = true;
  }
  return g;
}

double file_scale(const GraspsFileSpec& spec, const std::string& file_unit, double object_scale_to_mm) {
  double scale = spec.scale_to_mm > 0 ? spec.scale_to_mm : object_scale_to_mm;
  if (!file_unit.empty()) {
    const double in_file = parse_length_unit(file_unit, spec.path.string() + ": unit");
    if (spec.scale_to_mm > 0 && std::abs(in_file - spec.scale_to_mm) > 1e-12 * in_file) {
      fail(spec.path.string(), "unit",
           "the file says '" + file_unit + "' but the job's grasps_file.unit says '" + spec.unit +
               "'; give one of them or make them agree");
    }
    scale = in_file;
  }
  return scale;
}

void check_convention(const PoseConvention& convention, const SourceLocation& where) {
  const auto bad = [&](const std::string& message) { throw InvalidInput(format_location(where) + ": " + message); };
  if (!(convention.closing.norm() > 0) || !(convention.approach.norm() > 0)) bad("pose axes must be non-zero");
  if (std::abs(convention.closing.normalized().dot(convention.approach.normalized())) > 1e-6) {
    bad("pose.closing and pose.approach must be perpendicular");
  }
  if (!convention.contact_centre.allFinite()) bad("pose.contact_centre must be finite");
}

}  // namespace

std::vector<GraspSpec> read_grasps_file(const GraspsFileSpec& spec, double object_scale_to_mm) {
  if (!(object_scale_to_mm > 0) || !std::isfinite(object_scale_to_mm)) {
    throw InvalidInput(format_location(spec.where) + ": the object's unit scale is not a positive number");
  }
  check_convention(spec.pose, spec.where);
  std::string extension = spec.path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (extension != ".csv" && extension != ".json") {
    throw InvalidInput(format_location(spec.where) + ": grasp file " + spec.path.string() +
                       " must end in .csv or .json (the format is chosen by the extension)");
  }
  const std::string text = read_file(spec.path, max_grasps_file_bytes);
  std::vector<RawRow> rows;
  std::string file_unit;
  if (extension == ".csv") {
    rows = read_csv_rows(spec.path, text);
  } else {
    std::tie(rows, file_unit) = read_json_rows(spec.path, text);
  }
  if (rows.empty()) fail(spec.path.string(), "", "holds no grasp rows");
  const double to_mesh = file_scale(spec, file_unit, object_scale_to_mm) / object_scale_to_mm;
  std::vector<GraspSpec> grasps;
  grasps.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RawRow& row = rows[i];
    GraspSpec g = row.values.count("m00") != 0 ? pose_grasp(row, spec.pose, to_mesh) : contact_grasp(row, to_mesh);
    g.label = row.label;
    g.where = {spec.path, row.line, "row " + std::to_string(i + 1)};
    grasps.push_back(std::move(g));
  }
  return grasps;
}

}  // namespace tipforge
