// The household example (examples/household/job.yaml: tips trained on scaled built-in cylinders,
// boxes and spheres, never on the YCB meshes) against the flat tips on the five YCB objects of
// ../shared/data, through the built executable as docs/design-notes.md ("A household training set
// (issue 12)") runs it: every pull lies in [0, cap], and the best designed pair holds at least as
// much as flat, less a small tolerance, on most of the objects.

#include "cli_run.hpp"
#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#ifdef TIPFORGE_EXECUTABLE

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// Checks every `stability` block under `node` (the pair's, the flat baseline's, the other pairs'):
/// each pull in [0, cap]; counts them.
int expect_pulls_in_range(const json& node, const std::string& where) {
  int blocks = 0;
  if (node.is_object()) {
    if (node.contains("pull_n") && node.contains("model")) {
      const double cap = node["model"]["cap_n"].get<double>();
      for (const auto& [direction, pull] : node["pull_n"].items()) {
        EXPECT_GE(pull.get<double>(), 0.0) << where << " " << direction;
        EXPECT_LE(pull.get<double>(), cap) << where << " " << direction;
      }
      ++blocks;
    }
    for (const auto& [key, child] : node.items()) blocks += expect_pulls_in_range(child, where + "/" + key);
  } else if (node.is_array()) {
    for (const json& child : node) blocks += expect_pulls_in_range(child, where);
  }
  return blocks;
}

TEST(HouseholdExample, DesignedPairsHoldAtLeastAsMuchAsFlatOnMostYcbObjects) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const fs::path dir = testing::fresh_temp_dir();
  const fs::path job = testing::source_dir() / "examples" / "household" / "job.yaml";
  const testing::CliRun design =
      testing::run_in(dir, TIPFORGE_EXECUTABLE, "design " + testing::shell_quoted(job.string()) + " --out D");
  ASSERT_EQ(design.exit_code, 0) << design.out << design.err;
  // Every pair of the design's tips, each tip with itself included.
  const json design_file = json::parse(read_file(dir / "D" / "design.json"));
  std::vector<std::string> names;
  for (const json& tip : design_file["tips"]) names.push_back(tip["name"].get<std::string>());
  ASSERT_GE(names.size(), 2U);
  std::string pairs;
  for (std::size_t a = 0; a < names.size(); ++a) {
    for (std::size_t b = a; b < names.size(); ++b) pairs += " --pair " + names[a] + "," + names[b];
  }
  std::string objects;
  const char* const ycb[] = {"YcbBanana", "YcbGelatinBox", "YcbMustardBottle", "YcbPowerDrill", "YcbTomatoSoupCan"};
  for (const char* name : ycb)
    objects += " " + testing::shell_quoted((data / "objects" / (std::string(name) + ".obj")).string());
  const testing::CliRun plan = testing::run_in(dir, TIPFORGE_EXECUTABLE,
                                               "plan --design D/design.json" + pairs + " --objects" + objects +
                                                   " --unit m --slot 3 --perturb 0 --threads 2 --out P");
  ASSERT_EQ(plan.exit_code, 0) << plan.out << plan.err;

  // The best designed pair per object against flat (min_n, the paper's four pulls).
  const json summary = json::parse(read_file(dir / "P" / "summary.json"));
  std::map<std::string, double> best;
  std::map<std::string, double> flat;
  for (const json& row : summary["results"]) {
    const std::string object = row["object"].get<std::string>();
    if (row["feasible"].get<bool>()) {
      best[object] = std::max(best.count(object) != 0U ? best[object] : 0.0, row["stability_n"].get<double>());
    }
    if (row["flat_feasible"].get<bool>()) flat[object] = row["flat_stability_n"].get<double>();
  }
  constexpr double tolerance_n = 0.5;  // a tie within the pull test's sampling of the pads
  int holds = 0;
  for (const char* name : ycb) {
    const json plan_file = json::parse(read_file(dir / "P" / name / "plan.json"));
    EXPECT_GT(expect_pulls_in_range(plan_file, name), 0) << name;
    const double designed = best.count(name) != 0U ? best[name] : 0.0;
    const double baseline = flat.count(name) != 0U ? flat[name] : 0.0;
    std::printf("[ info ] %-17s best designed min_n %6.2f N, flat %6.2f N\n", name, designed, baseline);
    if (designed >= baseline - tolerance_n) ++holds;
  }
  EXPECT_GE(holds, 3) << "designed >= flat - " << tolerance_n << " N on only " << holds << " of 5 YCB objects";
}

}  // namespace
}  // namespace tipforge

#endif  // TIPFORGE_EXECUTABLE
