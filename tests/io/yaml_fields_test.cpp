// The shared YAML field validation (src/io/yaml_fields.hpp) used by job files, mount templates and
// gripper models: every message names the file, line and key path and says what was expected.

#include "yaml_fields.hpp"

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

namespace tipforge::yaml_detail {
namespace {

const Where top{"model.yaml", 1, ""};

// `action` must throw InvalidInput whose message contains every fragment.
void expect_invalid(const std::function<void()>& action, std::initializer_list<std::string> fragments) {
  EXPECT_TRUE(testing::throws_naming<InvalidInput>(action, "InvalidInput", fragments));
}

// Reads every key of `text` (allowed: `allowed`) and nothing else.
void read_all(const std::string& text, const std::vector<std::string>& allowed) {
  read_mapping(load_document(text, "model.yaml"), top, allowed,
               [](const std::string&, const YAML::Node&, const Where&) {});
}

TEST(YamlFields, WhereTextLeavesOutWhatIsUnknown) {
  EXPECT_EQ((Where{"a.yaml", 3, "rail.web"}).text(), "a.yaml:3: rail.web");
  EXPECT_EQ((Where{"a.yaml", 0, "rail.web"}).text(), "a.yaml: rail.web");
  EXPECT_EQ((Where{"a.yaml", 0, ""}).text(), "a.yaml");
  EXPECT_EQ((Where{"", 0, "override x"}).text(), "override x");
  expect_invalid([] { (Where{"a.yaml", 3, "k"}).fail("bad"); }, {"a.yaml:3: k: bad"});
}

TEST(YamlFields, SuggestionForCloseWordsOnly) {
  EXPECT_EQ(edit_distance("width", "width"), 0u);
  EXPECT_EQ(edit_distance("widht", "width"), 1u);  // a transposition counts once
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(suggestion("widht", {"length", "width"}), "; did you mean 'width'?");
  EXPECT_EQ(suggestion("colour", {"length", "width"}), "");
  EXPECT_EQ(suggestion("x", {}), "");
  EXPECT_EQ(join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(num(0.1), "0.1");
}

TEST(YamlFields, UnknownKeyNamesLineSuggestionAndAllowedKeys) {
  expect_invalid(
      [] {
        read_all("name: x\nwidht: 3\n", {"name", "width"});
      },
      {"model.yaml:2: widht: unknown key; did you mean 'width'?", "(allowed here: name, width)"});
  // An empty `allowed` takes any key.
  EXPECT_NO_THROW(read_all("anything: 1\nelse: 2\n", {}));
}

TEST(YamlFields, NestedKeysCarryTheirPathAndLine) {
  const YAML::Node root = load_document("rail:\n  web: 1\n  flange: [1, 2]\n", "model.yaml");
  std::vector<std::string> seen;
  read_mapping(root, top, {"rail"}, [&](const std::string&, const YAML::Node& value, const Where& at) {
    read_mapping(value, at, {"web", "flange"},
                 [&](const std::string&, const YAML::Node&, const Where& w) { seen.push_back(w.text()); });
  });
  EXPECT_EQ(seen, (std::vector<std::string>{"model.yaml:2: rail.web", "model.yaml:3: rail.flange"}));
}

TEST(YamlFields, DuplicateAndNonScalarKeys) {
  expect_invalid(
      [] {
        read_all("a: 1\nb: 2\na: 3\n", {"a", "b"});
      },
      {"model.yaml:3: a: duplicate key (first given on line 1)"});
  expect_invalid([] { read_all("[a, b]: 1\n", {"a"}); }, {"model.yaml:1", "expected a plain key"});
  expect_invalid(
      [] {
        read_all("- a\n", {"a", "b"});
      },
      {"model.yaml:1: expected a mapping of keys (a, b), got a list"});
}

TEST(YamlFields, MissingRequiredKey) {
  expect_invalid(
      [] {
        require_keys({"name"}, {"name", "mount"}, top);
      },
      {"model.yaml:1: missing required key 'mount'"});
  EXPECT_NO_THROW(require_keys({"name", "mount"}, {"name", "mount"}, top));
  expect_invalid([] { fail_missing_key(top, "rail.end_z_mm", "section 'rail' lists: end_z_mm"); },
                 {"missing required key 'rail.end_z_mm' (section 'rail' lists: end_z_mm)"});
}

TEST(YamlFields, WrongTypesSayWhatWasExpectedAndGot) {
  const Where at{"model.yaml", 4, "body.width_mm"};
  expect_invalid([&] { (void)parse_number(YAML::Load("wide"), at, "a positive number (mm)"); },
                 {"model.yaml:4: body.width_mm: expected a positive number (mm), got 'wide'"});
  expect_invalid([&] { (void)parse_number(YAML::Load("[1, 2]"), at); }, {"expected a finite number, got a list"});
  expect_invalid([&] { (void)parse_number(YAML::Load(".inf"), at); }, {"got '.inf'"});
  expect_invalid([&] { (void)parse_positive(YAML::Load("-2"), at, "a positive number (mm)"); },
                 {"expected a positive number (mm), got '-2'"});
  expect_invalid([&] { (void)parse_non_negative(YAML::Load("-0.5"), at, "a number ≥ 0 (mm)"); },
                 {"expected a number ≥ 0 (mm), got '-0.5'"});
  expect_invalid([&] { (void)parse_scalar(YAML::Load("{a: 1}"), at); }, {"expected a text, got a mapping"});
  expect_invalid([&] { (void)parse_text(YAML::Load("''"), at, "a name"); }, {"expected a name, got an empty text"});
  expect_invalid([&] { (void)parse_bool(YAML::Load("maybe"), at); }, {"expected true or false, got 'maybe'"});
  expect_invalid(
      [&] {
        (void)parse_choice(YAML::Load("uniform_cots"), at, {"branch_and_bound", "uniform_cost"});
      },
      {"expected one of branch_and_bound, uniform_cost, got 'uniform_cots'; did you mean 'uniform_cost'?"});
  EXPECT_DOUBLE_EQ(parse_number(YAML::Load("2.5"), at), 2.5);
  EXPECT_DOUBLE_EQ(parse_non_negative(YAML::Load("0"), at, "a number ≥ 0 (mm)"), 0.0);
  EXPECT_TRUE(parse_bool(YAML::Load("yes"), at));
  EXPECT_EQ(parse_scalar(YAML::Load("''"), at), "");
}

TEST(YamlFields, IntegersAreDigitsInRange) {
  const Where at{"model.yaml", 2, "slots.count"};
  EXPECT_EQ(parse_integer(YAML::Load("+4"), at, 1, 10, "a whole number in 1 … 10"), 4);
  for (const char* bad : {"0", "11", "2.5", "1e1", "four", ""}) {
    expect_invalid([&] { (void)parse_integer(YAML::Load(bad), at, 1, 10, "a whole number in 1 … 10"); },
                   {"model.yaml:2: slots.count: expected a whole number in 1 … 10, got"});
  }
  EXPECT_EQ(parse_unsigned(YAML::Load("18446744073709551615"), at, "a seed"), 18446744073709551615ull);
  expect_invalid([&] { (void)parse_unsigned(YAML::Load("-1"), at, "a seed"); }, {"expected a seed, got '-1'"});
}

TEST(YamlFields, ListLengthAndItemLines) {
  const YAML::Node root = load_document("origin:\n  - 1\n  - 2\ntravel: [0, x]\nshort: [1, 2]\n", "model.yaml");
  const Where origin = top.child("origin", root["origin"]);
  expect_invalid([&] { (void)parse_vector3(root["origin"], origin, "mm"); },
                 {"origin: expected a list of 3 finite numbers [x, y, z] (mm), got a list of 2"});
  EXPECT_EQ(parse_numbers(root["origin"], origin, 2, "two numbers", "a number"), (std::vector<double>{1, 2}));
  // An item's error names its index and its own line.
  expect_invalid(
      [&] { (void)parse_numbers(root["travel"], top.child("travel", root["travel"]), 2, "two", "a number (mm)"); },
      {"model.yaml:4: travel[1]: expected a number (mm), got 'x'"});
  expect_invalid([&] { (void)parse_vector3(root["short"], top.child("short", root["short"]), ""); },
                 {"model.yaml:5: short: expected a list of 3 finite numbers [x, y, z], got a list of 2"});
  std::vector<std::string> items;
  read_list(root["origin"], origin, "a list",
            [&](std::size_t, const YAML::Node&, const Where& at) { items.push_back(at.text()); });
  EXPECT_EQ(items, (std::vector<std::string>{"model.yaml:2: origin[0]", "model.yaml:3: origin[1]"}));
  expect_invalid([&] { read_list(root["travel"][0], origin, "a list of boxes", {}); },
                 {"expected a list of boxes, got '0'"});
}

TEST(YamlFields, DocumentAndSchemaVersion) {
  expect_invalid([] { (void)load_document("a: [1, 2\nb: 3\n", "bad.yaml"); }, {"bad.yaml:", "not valid YAML"});
  const auto check = [](const std::string& text) {
    check_schema_version(load_document(text, "m.yaml"), "m.yaml", "tipforge_mount", "mount");
  };
  EXPECT_NO_THROW(check("tipforge_mount: 1\nname: x\n"));
  expect_invalid([&] { check("- 1\n"); },
                 {"m.yaml:1: expected a mapping that starts with 'tipforge_mount: 1', got a list"});
  expect_invalid([&] { check("name: x\n"); },
                 {"m.yaml:1: missing required key 'tipforge_mount' (the schema version; this tipforge reads 1)"});
  expect_invalid([&] { check("name: x\ntipforge_mount: 2\n"); },
                 {"m.yaml:2: tipforge_mount: unsupported mount schema version '2' (this tipforge reads version 1)"});
}

TEST(YamlFields, VersionedFileIsReadAndChecked) {
  const std::filesystem::path dir = tipforge::testing::fresh_temp_dir();
  write_text_file_atomically(dir / "good.yaml", "tipforge_gripper: 1\nname: g\n");
  write_text_file_atomically(dir / "old.yaml", "name: g\n");
  const YAML::Node root = load_versioned_file(dir / "good.yaml", "tipforge_gripper", "gripper");
  EXPECT_EQ(parse_scalar(root["name"], top), "g");
  expect_invalid([&] { (void)load_versioned_file(dir / "old.yaml", "tipforge_gripper", "gripper"); },
                 {(dir / "old.yaml").string() + ":1: missing required key 'tipforge_gripper'"});
  EXPECT_THROW_NAMING((void)load_versioned_file(dir / "absent.yaml", "tipforge_gripper", "gripper"), IoError,
                      "absent.yaml", "file not found");
}

}  // namespace
}  // namespace tipforge::yaml_detail
