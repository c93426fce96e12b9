#include "tipforge/report/plots.hpp"
#include "expect_error.hpp"

#include "test_support.hpp"
#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <gtest/gtest.h>

namespace tipforge {
namespace {

TEST(ResidualColor, SymmetricScale) {
  const ResidualColor zero = residual_color(0.0, 1.0);
  EXPECT_EQ(zero.r, 255);
  EXPECT_EQ(zero.g, 255);
  EXPECT_EQ(zero.b, 255);
  const ResidualColor pos = residual_color(1.0, 1.0);
  const ResidualColor neg = residual_color(-1.0, 1.0);
  EXPECT_GT(pos.r, pos.b);
  EXPECT_GT(neg.b, neg.r);
  const ResidualColor beyond = residual_color(5.0, 1.0);
  EXPECT_EQ(beyond.g, pos.g);  // saturates
}

TEST(ElbowPlot, WritesSvgAndPng) {
  const auto dir = testing::fresh_temp_dir();
  const std::vector<double> w = {4.0, 2.0, 0.5, 0.4, 0.35, 0.3};
  write_elbow_plot(dir / "elbow.svg", w, 3);
  const std::string svg = read_file(dir / "elbow.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  write_elbow_plot(dir / "elbow.png", w, 3);
  const std::string png = read_file(dir / "elbow.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(ElbowPlot, RejectsBadArguments) {
  const auto dir = testing::fresh_temp_dir();
  EXPECT_THROW_NAMING(write_elbow_plot(dir / "e.svg", {}, 1), InvalidInput, "e.svg", "at least one W(K) value");
  EXPECT_THROW_NAMING(write_elbow_plot(dir / "e.svg", {1.0, 0.5}, 3), InvalidInput, "e.svg",
                      "chosen K = 3 is outside 1..2");
  EXPECT_FALSE(std::filesystem::exists(dir / "e.svg"));
}

TEST(HeatMap, WritesPngWithPoints) {
  const auto dir = testing::fresh_temp_dir();
  HeatMap map;
  map.title = "test";
  for (int i = 0; i < 100; ++i) {
    map.xy.emplace_back(-7.0 + 0.14 * i, -9.0 + 0.18 * i);
    map.residual_mm.push_back(-1.0 + 0.02 * i);
  }
  write_heat_map_png(dir / "map.png", map);
  EXPECT_EQ(read_file(dir / "map.png").substr(1, 3), "PNG");
  map.residual_mm.pop_back();
  EXPECT_THROW_NAMING(write_heat_map_png(dir / "bad.png", map), InvalidInput, "bad.png", "100 points but 99 residuals");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

}  // namespace
}  // namespace tipforge
