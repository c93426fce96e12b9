// The YAML field validation shared by load_job (io), load_mount_template (solid) and
// load_gripper_model (plan); see yaml_fields.hpp.

#include "yaml_fields.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <system_error>

namespace tipforge::yaml_detail {

std::string Where::text() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!key.empty()) s += (s.empty() ? "" : ": ") + key;
  return s;
}

void Where::fail(const std::string& message) const {
  throw InvalidInput(text() + ": " + message);
}

Where Where::child(const std::string& sub, const YAML::Node& node) const {
  return {file, line_of(node, line), key.empty() ? sub : key + "." + sub};
}

Where Where::item(std::size_t index, const YAML::Node& node) const {
  return {file, line_of(node, line), key + "[" + std::to_string(index) + "]"};
}

int line_of(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? fallback : mark.line + 1;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "'" + node.Scalar() + "'";
}

std::string join(const std::vector<std::string>& words) {
  return join_words(words);
}

std::string num(double value) {
  return format_number(value, 6);
}

namespace {

/// Adds the expanded size of `node` to `total`; false once it passes `limit` or nests deeper than
/// yaml-cpp's own parser allows (aliases are walked each time they are used, so the walk stops
/// early; an alias inside its own anchor would otherwise recurse for ever).
bool add_expanded_size(const YAML::Node& node, std::uintmax_t& total, std::uintmax_t limit, int depth = 0) {
  total += 1;
  if (depth > 2000) total = limit + 1;
  if (node.IsScalar()) total += node.Scalar().size();
  if (total > limit) return false;
  if (node.IsSequence() || node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (node.IsMap()) {
        if (!add_expanded_size(it->first, total, limit, depth + 1) ||
            !add_expanded_size(it->second, total, limit, depth + 1))
          return false;
      } else if (!add_expanded_size(*it, total, limit, depth + 1)) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

YAML::Node load_document(const std::string& bytes, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(bytes);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    Where{file, line, ""}.fail("not valid YAML: " + e.msg);
  }
  std::uintmax_t total = 0;
  if (!add_expanded_size(root, total, max_yaml_expanded_bytes)) {
    Where{file, 0, ""}.fail("with its aliases (*name) expanded the document holds more than " +
                            std::to_string(max_yaml_expanded_bytes >> 20) +
                            " MiB, the limit; use fewer aliases of long values");
  }
  return root;
}

void check_schema_version(const YAML::Node& root, const std::string& file, const std::string& version_key,
                          const std::string& kind) {
  const Where top{file, 1, ""};
  if (!root.IsMap()) top.fail("expected a mapping that starts with '" + version_key + ": 1', got " + describe(root));
  const YAML::Node version = root[version_key];  // const lookup: inserts nothing
  if (!version) fail_missing_key(top, version_key, "the schema version; this tipforge reads 1");
  if (!version.IsScalar() || version.Scalar() != "1") {
    Where{file, line_of(version, 1), version_key}.fail("unsupported " + kind + " schema version " + describe(version) +
                                                       " (this tipforge reads version 1)");
  }
}

YAML::Node load_versioned_file(const std::filesystem::path& path, const std::string& version_key,
                               const std::string& kind) {
  const std::string file = path.string();
  YAML::Node root = load_document(read_file(path, max_yaml_file_bytes), file);
  check_schema_version(root, file, version_key, kind);
  return root;
}

void read_mapping(const YAML::Node& node, const Where& where, const std::vector<std::string>& allowed,
                  const KeyVisitor& visit) {
  if (!node.IsMap()) where.fail("expected a mapping of keys (" + join(allowed) + "), got " + describe(node));
  std::map<std::string, int> seen;  // key → its line
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) {
      Where at = where;
      at.line = line_of(it->first, where.line);
      at.fail("expected a plain key, got a list or mapping as a key");
    }
    const std::string key = it->first.Scalar();
    const Where at = where.child(key, it->first);
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      at.fail("unknown key" + suggestion(key, allowed) + " (allowed here: " + join(allowed) + ")");
    }
    if (const auto previous = seen.find(key); previous != seen.end()) {
      at.fail("duplicate key (first given on line " + std::to_string(previous->second) + ")");
    }
    seen.emplace(key, at.line);
    visit(key, it->second, at);
  }
}

void read_list(const YAML::Node& node, const Where& where, const std::string& expected, const ItemVisitor& visit) {
  if (!node.IsSequence()) where.fail("expected " + expected + ", got " + describe(node));
  for (std::size_t k = 0; k < node.size(); ++k) visit(k, node[k], where.item(k, node[k]));
}

void fail_missing_key(const Where& where, const std::string& key, const std::string& detail) {
  where.fail("missing required key '" + key + "'" + (detail.empty() ? "" : " (" + detail + ")"));
}

void require_keys(const std::set<std::string>& given, const std::vector<std::string>& required, const Where& where) {
  for (const std::string& key : required) {
    if (given.count(key) == 0) fail_missing_key(where, key);
  }
}

std::string parse_scalar(const YAML::Node& node, const Where& where, const std::string& expected) {
  if (!node.IsDefined() || !node.IsScalar()) where.fail("expected " + expected + ", got " + describe(node));
  return node.Scalar();
}

std::string parse_text(const YAML::Node& node, const Where& where, const std::string& expected) {
  std::string s = parse_scalar(node, where, expected);
  if (s.empty()) where.fail("expected " + expected + ", got an empty text");
  return s;
}

double parse_number(const YAML::Node& node, const Where& where, const std::string& expected) {
  (void)parse_scalar(node, where, expected);
  double value = 0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    where.fail("expected " + expected + ", got " + describe(node));
  }
  if (!std::isfinite(value)) where.fail("expected " + expected + ", got " + describe(node));
  return value;
}

double parse_positive(const YAML::Node& node, const Where& where, const std::string& expected) {
  const double value = parse_number(node, where, expected);
  if (!(value > 0)) where.fail("expected " + expected + ", got " + describe(node));
  return value;
}

double parse_non_negative(const YAML::Node& node, const Where& where, const std::string& expected) {
  const double value = parse_number(node, where, expected);
  if (!(value >= 0)) where.fail("expected " + expected + ", got " + describe(node));
  return value;
}

namespace {

/// Digits of a whole number: the scalar without a leading '+'; throws when it is not a scalar.
template <typename Integer>
Integer parse_digits(const YAML::Node& node, const Where& where, const std::string& expected) {
  const std::string s = parse_scalar(node, where, expected);
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  Integer value = 0;
  const auto [end, error] = std::from_chars(first, last, value);
  if (first == last || error != std::errc() || end != last) {
    where.fail("expected " + expected + ", got " + describe(node));
  }
  return value;
}

}  // namespace

long long parse_integer(const YAML::Node& node, const Where& where, long long min, long long max,
                        const std::string& expected) {
  const auto value = parse_digits<long long>(node, where, expected);
  if (value < min || value > max) where.fail("expected " + expected + ", got " + describe(node));
  return value;
}

std::uint64_t parse_unsigned(const YAML::Node& node, const Where& where, const std::string& expected) {
  return parse_digits<std::uint64_t>(node, where, expected);  // from_chars rejects '-' for unsigned
}

bool parse_bool(const YAML::Node& node, const Where& where) {
  (void)parse_scalar(node, where, "true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    where.fail("expected true or false, got " + describe(node));
  }
}

std::string parse_choice(const YAML::Node& node, const Where& where, const std::vector<std::string>& choices) {
  const std::string expected = "one of " + join(choices);
  std::string s = parse_scalar(node, where, expected);
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    where.fail("expected " + expected + ", got " + describe(node) + suggestion(s, choices));
  }
  return s;
}

std::vector<double> parse_numbers(const YAML::Node& node, const Where& where, std::size_t count,
                                  const std::string& expected, const std::string& expected_item) {
  if (!node.IsSequence() || node.size() != count) {
    where.fail("expected " + expected + ", got " +
               (node.IsSequence() ? "a list of " + std::to_string(node.size()) : describe(node)));
  }
  std::vector<double> values;
  values.reserve(count);
  for (std::size_t k = 0; k < count; ++k)
    values.push_back(parse_number(node[k], where.item(k, node[k]), expected_item));
  return values;
}

Eigen::Vector3d parse_vector3(const YAML::Node& node, const Where& where, const std::string& unit) {
  const std::string suffix = unit.empty() ? "" : " (" + unit + ")";
  const std::vector<double> v =
      parse_numbers(node, where, 3, "a list of 3 finite numbers [x, y, z]" + suffix, "a finite number" + suffix);
  return {v[0], v[1], v[2]};
}

}  // namespace tipforge::yaml_detail
