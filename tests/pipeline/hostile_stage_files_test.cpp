// Issue 17: names and paths read from stage files must not leave the output folder, overwrite
// another tip or the flat baseline, or make a meaningless solid. Minimal stage files are written
// here by hand; every case must fail before anything is built or written.

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/pipeline/fit_stage.hpp"
#include "tipforge/pipeline/solid_stage.hpp"
#include "tipforge/stage_files/clusters_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

json flat_patch() {
  json rows = json::array();
  for (int i = 0; i < 4; ++i) {
    json row = json::array();
    for (int j = 0; j < 4; ++j) row.push_back({-7.5 + 5.0 * i, -10.0 + 20.0 * j / 3.0, 0.0});
    rows.push_back(row);
  }
  return rows;
}

json design_with(const std::vector<std::string>& names, double h = 10.0) {
  json tips = json::array();
  for (const std::string& name : names) tips.push_back({{"name", name}, {"control_points", flat_patch()}});
  return {{"schema", "tipforge.design/1"},
          {"inputs", json::array()},
          {"pad", {{"w", 15.0}, {"l", 20.0}, {"h", h}}},
          {"tips", tips}};
}

void expect_solid_refused(const json& design, const std::string& needle) {
  const fs::path root = testing::fresh_temp_dir();
  const fs::path dir = root / "a" / "b" / "c";
  write_text_file_atomically(dir / "design.json", design.dump());
  try {
    (void)run_solid_stage(dir / "design.json", dir, SolidStageOptions{});
    ADD_FAILURE() << "accepted: " << design.dump();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root / "escaped.stl"));
  EXPECT_FALSE(fs::exists(dir / "solids.json"));
}

TEST(HostileStageFiles, SolidRefusesTipNamesThatLeaveTheFolderRepeatOrShadowTheBaseline) {
  expect_solid_refused(design_with({"x/../../../escaped"}), "tips[0].name: 'x/../../../escaped' contains '..'");
  expect_solid_refused(design_with({"I", "II", "I"}), "tips[2].name: 'I' names another tip too");
  expect_solid_refused(design_with({"I", "flat"}), "tips[1].name: 'flat' is reserved");
  expect_solid_refused(design_with({"I"}, -10.0), "pad: expected w, l and h > 0 mm");
  expect_solid_refused(design_with({}), "tips: expected at least one");
}

TEST(HostileStageFiles, FitRefusesAreaFilesAndIdsThatLeaveTheFolder) {
  const fs::path root = testing::fresh_temp_dir();
  const fs::path dir = root / "out";
  auto clusters = [](const std::string& id, const std::string& file) {
    ClustersFile c;
    c.fingertip = {15.0, 20.0, 10.0, 0.5};
    ClustersArea area;
    area.id = id;
    area.file = file;
    area.hash = "0000000000000000";
    c.areas.push_back(area);
    c.difference = Eigen::MatrixXd::Zero(1, 1);
    c.w = {0.0};
    c.chosen.k = 1;
    c.chosen.assignment = {0};
    c.per_k = {c.chosen};
    return c;
  };
  for (const auto& [id, file, needle] :
       {std::tuple<std::string, std::string, std::string>{"area_00", "../../outside.ply", "areas[0].file"},
        {"area_00", "/etc/hostname", "areas[0].file"},
        {"../../area", "areas/area_00.ply", "areas[0].id"}}) {
    write_clusters(dir / "clusters.json", clusters(id, file));
    try {
      (void)run_fit_stage(dir);
      ADD_FAILURE() << "accepted " << id << " " << file;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tipforge
