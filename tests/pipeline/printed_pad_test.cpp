// Issue 13 on the bundled example: each tip's support, the printed pad against the fitted surface,
// the pad shift and thickness from supported geometry, and design.json / solids.json records.

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/fit/residual.hpp"
#include "tipforge/io/job.hpp"
#include "tipforge/io/point_cloud_io.hpp"
#include "tipforge/pipeline/design_stage.hpp"
#include "tipforge/solid/mount.hpp"
#include "tipforge/stage_files/solids_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

namespace tipforge {
namespace {

struct ExampleRun {
  std::filesystem::path dir;
  DesignStageResult result;
};

// One run of the example per test process (ctest runs each test alone), in its own folder.
const ExampleRun& example() {
  static const ExampleRun run = [] {
    ExampleRun r;
    r.dir = testing::fresh_temp_dir() / "example";
    DesignStageOptions options;
    options.templates_dir = testing::source_dir() / "templates";
    r.result = run_design(load_job(testing::source_dir() / "examples" / "baxter" / "job.yaml"), r.dir, options);
    return r;
  }();
  return run;
}

std::vector<AreaPoints> members_of(const DesignedTip& tip) {
  std::vector<AreaPoints> out;
  for (const std::string& id : tip.members) {
    out.push_back(load_point_cloud(example().dir / "areas" / (id + ".ply")).points);
  }
  return out;
}

MountTemplate baxter_mount() {
  return load_mount_template(testing::source_dir() / "templates" / "mounts" / "baxter_electric.yaml");
}

TEST(PrintedPad, DesignJsonKeepsEachTipsSupport) {
  const Design design = load_design(example().dir / "design.json");
  const Design& fitted = example().result.fit.design;
  ASSERT_EQ(design.tips.size(), 3u);
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    ASSERT_TRUE(design.tips[t].support) << design.tips[t].name;
    const PadSupport& read = *design.tips[t].support;
    const PadSupport& made = *fitted.tips[t].support;
    EXPECT_EQ(read.mask(), made.mask());
    EXPECT_DOUBLE_EQ(read.low_mm(), made.low_mm());
    EXPECT_DOUBLE_EQ(read.high_mm(), made.high_mm());
    // The support is the members' coverage, recomputed from the area files.
    const PadSupport again = compute_pad_support(members_of(design.tips[t]), design.pad);
    EXPECT_EQ(again.mask(), read.mask());
    EXPECT_GT(read.fraction(), 0.3);
    EXPECT_LT(read.fraction(), 0.95);
  }
}

TEST(PrintedPad, UnsupportedPlateauIsAtMostFivePercentOfEachPad) {
  const Design design = load_design(example().dir / "design.json");
  for (const DesignedTip& tip : design.tips) {
    const PrintedPad printed = printed_pad(tip, design);
    const PrintedPadFigures after = printed_pad_figures(printed.height_function(), tip.surface, *tip.support, 0.2);
    EXPECT_LE(after.plateau_fraction, 0.05) << tip.name;
    EXPECT_NEAR(after.plateau_fraction, tip.printed.plateau_fraction, 1e-12) << tip.name;
    // The rim rule's ramp: unsupported geometry that falls off, nearly flat (slope < 5 %) on at most
    // 1 % of the pad (0.1–0.2 % measured).
    EXPECT_EQ(tip.falloff, PadFalloff::rim) << tip.name;
    EXPECT_DOUBLE_EQ(tip.falloff_mm, PrintedPadOptions{}.falloff_mm) << tip.name;
    EXPECT_LE(after.near_flat_unsupported_fraction, 0.01) << tip.name;
    EXPECT_NEAR(after.near_flat_unsupported_fraction, tip.printed.near_flat_unsupported_fraction, 1e-12) << tip.name;
    // The slab clamp printed before: a plateau at +h/2 over 20–55 % of the pad.
    const double half = design.depth_mm / 2;
    const BezierPatch& s = tip.surface;
    const PrintedPadFigures before = printed_pad_figures(
        [&](double x, double y) { return std::clamp(s.height_at(x, y), -half, half); }, s, *tip.support, 0.2);
    EXPECT_GT(before.plateau_fraction, 0.15) << tip.name;
    // Never above the highest or below the deepest supported point.
    EXPECT_LE(after.printed_high_mm, tip.support->high_mm() + 1e-9);
    EXPECT_GE(after.printed_low_mm, printed.floor_mm - 0.01);  // S curves below its nodes by µm
  }
}

TEST(PrintedPad, MembersFitThePrintedTipAsWellAsTheFittedSurface) {
  const Design design = load_design(example().dir / "design.json");
  for (const DesignedTip& tip : design.tips) {
    const PrintedPad printed = printed_pad(tip, design);
    for (const AreaPoints& area : members_of(tip)) {
      double fitted = 0, print = 0;
      for (const Eigen::Vector3d& p : area) {
        fitted += std::pow(p.z() - tip.surface.height_at(p.x(), p.y()), 2);
        print += std::pow(p.z() - printed.height_at(p.x(), p.y()), 2);
      }
      EXPECT_LE(std::sqrt(print), 1.1 * std::sqrt(fitted)) << tip.name;
      std::cout << "[ info ] tip " << tip.name
                << ": member RMS printed / fitted = " << std::sqrt(print / static_cast<double>(area.size())) << " / "
                << std::sqrt(fitted / static_cast<double>(area.size())) << " mm\n";
    }
  }
}

TEST(PrintedPad, ShiftAndThicknessComeFromSupportedGeometry) {
  const Design design = load_design(example().dir / "design.json");
  const SolidsFile solids = load_solids(example().dir / "solids.json");
  const MountTemplate mount = baxter_mount();
  const MountGeometry geometry = mount_geometry(mount);
  // How far F's origin sits above the lowest allowed pad point (0.686 − 0.1 mm for Baxter).
  const double allowance = mount.fingertip_to_tip.translation.y() - geometry.front_y - mount.pad.min_height_mm;
  const SolidsFileTip* flat = nullptr;
  for (const SolidsFileTip& t : solids.tips) {
    if (t.name == "flat") flat = &t;
  }
  ASSERT_NE(flat, nullptr);
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    const DesignedTip& tip = design.tips[t];
    const SolidsFileTip& solid = solids.tips[t];
    ASSERT_EQ(solid.name, tip.name);
    const PrintedPad printed = printed_pad(tip, design);
    // Against a flat front face the shift would be what the deepest supported point needs; a pad
    // lying above F's origin moves in until its lowest point is pad.min_height above it. Where the
    // slot leaves room the pad sinks into the body (docs/mounts.md, steps 2 and 4), so the shift is
    // at most that, and exactly that for tips whose deepest supported point lies over the ridge
    // channel (I moves in, III's deepest point is on its centre line).
    const double m = mount.pad.min_height_mm;
    const double flat_face = std::max(-printed.floor_mm - allowance, std::min(0.0, m - printed.floor_mm));
    EXPECT_LE(solid.pad_shift_mm, flat_face + 0.05) << tip.name;
    if (tip.name != "II") {
      EXPECT_NEAR(solid.pad_shift_mm, flat_face, 0.05) << tip.name;
    }
    EXPECT_LE(solid.pad_shift_mm, std::max(0.0, -tip.support->low_mm() - allowance) + 1e-9) << tip.name;
    EXPECT_GE(solid.min_wall_over_slot_mm, mount.slot.min_wall_mm - 1e-6) << tip.name;
    // Thickness: the flat tip's body plus the shift and the highest supported point.
    EXPECT_NEAR(solid.thickness_mm, flat->thickness_mm + solid.pad_shift_mm + tip.printed.printed_high_mm, 0.05)
        << tip.name;
    EXPECT_NEAR(solid.relief_mm, tip.support->high_mm() - tip.support->low_mm(), 1e-9);
    EXPECT_TRUE(solid.valid) << tip.name;
  }
}

// Issue 13's target on the example: tip II's deepest supported points lie beside the flange, so its
// pad sinks into the body there and its outward shift falls from 2.20 mm (flat front face) to
// 0.66 mm, within the 1 mm target; the pad is cut into the body and raised to the wall only off the
// support, and that raised share with the plateau stays within the 5 % target.
TEST(PrintedPad, TipIIsPadSinksIntoTheBodyWithinOneMillimetreOfShift) {
  const Design design = load_design(example().dir / "design.json");
  const SolidsFile solids = load_solids(example().dir / "solids.json");
  const MountTemplate mount = baxter_mount();
  const MountGeometry geometry = mount_geometry(mount);
  for (std::size_t t = 0; t < design.tips.size(); ++t) {
    if (design.tips[t].name != "II") continue;
    const SolidsFileTip& solid = solids.tips[t];
    EXPECT_TRUE(solid.sunk);
    EXPECT_GT(solid.pad_shift_mm, 0.0);
    EXPECT_LE(solid.pad_shift_mm, 1.0);
    EXPECT_LT(solid.floor_y_mm, geometry.front_y - 1.5);
    EXPECT_LE(solid.lifted_fraction + design.tips[t].printed.plateau_fraction, 0.05);
    // Thickness within the stock tip's 7.3 mm plus the relief its members need.
    EXPECT_LE(solid.thickness_mm, 7.3 + solid.relief_mm);
    EXPECT_TRUE(solid.valid);
    for (const ValidationCheck& c : solid.validation) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
    return;
  }
  FAIL() << "no tip II in the example's design";
}

// The fall-off rule is part of the design: a design.json written before the rim rule (no
// `falloff`) is printed with the surface rule, and an unknown rule is named.
TEST(PrintedPad, DesignJsonKeepsTheFallOffRule) {
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(example().dir / "design.json"));
  for (auto& tip : doc["tips"]) EXPECT_EQ(tip["support"]["falloff"], "rim");
  const auto dir = testing::fresh_temp_dir();
  doc["tips"][0]["support"].erase("falloff");
  std::ofstream(dir / "old.json") << doc.dump();
  const Design old = load_design(dir / "old.json");
  EXPECT_EQ(old.tips[0].falloff, PadFalloff::surface);
  EXPECT_EQ(old.tips[1].falloff, PadFalloff::rim);
  const PrintedPad printed = printed_pad(old.tips[0], old);
  EXPECT_EQ(printed.falloff, PadFalloff::surface);
  EXPECT_TRUE(printed.rim_mm.empty());
  doc["tips"][0]["support"]["falloff"] = "ramp";
  std::ofstream(dir / "bad.json") << doc.dump();
  EXPECT_THROW_NAMING((void)load_design(dir / "bad.json"), InvalidInput, "tips[0].support.falloff", "rim");
}

TEST(PrintedPad, TipsOfADesignWithoutASupportArePrintedWithTheSlabClamp) {
  Design design = load_design(example().dir / "design.json");
  DesignedTip tip = design.tips[1];
  tip.support.reset();
  const PrintedPad printed = printed_pad(tip, design);
  for (double x : {-7.0, 0.0, 7.0}) {
    for (double y : {-9.5, 0.0, 9.5}) {
      EXPECT_DOUBLE_EQ(printed.height_at(x, y), std::clamp(tip.surface.height_at(x, y), -5.0, 5.0));
    }
  }
}

}  // namespace
}  // namespace tipforge
