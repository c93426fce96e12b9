#include "tipforge/report/render.hpp"
#include "expect_error.hpp"

#include "test_support.hpp"
#include "tipforge/core/errors.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>

namespace tipforge {
namespace {

/// A decoded PNG (cairo), pixels as 0xRRGGBB.
struct Picture {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> pixels;
  [[nodiscard]] std::uint32_t at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  /// Pixels for which `pred(r, g, b)` holds.
  [[nodiscard]] std::size_t count(const std::function<bool(int, int, int)>& pred) const {
    std::size_t n = 0;
    for (std::uint32_t p : pixels)
      n += pred(static_cast<int>((p >> 16) & 0xff), static_cast<int>((p >> 8) & 0xff), static_cast<int>(p & 0xff)) ? 1
                                                                                                                   : 0;
    return n;
  }
};

Picture decode(const std::filesystem::path& path) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create_from_png(path.string().c_str()), &cairo_surface_destroy);
  EXPECT_EQ(cairo_surface_status(surface.get()), CAIRO_STATUS_SUCCESS) << path;
  Picture picture;
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) return picture;
  cairo_surface_flush(surface.get());
  picture.width = cairo_image_surface_get_width(surface.get());
  picture.height = cairo_image_surface_get_height(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  for (int y = 0; y < picture.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < picture.width; ++x) picture.pixels.push_back(row[x] & 0xffffffu);
  }
  return picture;
}

double luminance(const Rgb& c) {
  return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

TriangleMesh cube(double half) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? half : -half, (i & 2) ? half : -half, (i & 4) ? half : -half);
  }
  // Outward, counter-clockwise seen from outside.
  mesh.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

TEST(HeightColor, SequentialAndSaturating) {
  double previous = -1;
  for (int i = 0; i <= 20; ++i) {
    const double l = luminance(height_color(-5.0 + 0.5 * i, -5.0, 5.0));
    EXPECT_GT(l, previous) << "luminance must rise with z";
    previous = l;
  }
  const Rgb below = height_color(-50, -5, 5);
  const Rgb low = height_color(-5, -5, 5);
  EXPECT_EQ(below.r, low.r);
  EXPECT_EQ(below.g, low.g);
  EXPECT_EQ(below.b, low.b);
}

TEST(HeightMap, PointsAndSurfaceMaps) {
  const auto dir = testing::fresh_temp_dir();
  HeightMapOptions options;
  options.pixels_per_mm = 10;
  options.color_bar = false;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 50; ++j) points.emplace_back(-7 + 0.35 * i, -9 + 0.36 * j, -5 + 0.25 * i);
  }
  write_points_height_map_png(dir / "points.png", points, options);
  const Picture p = decode(dir / "points.png");
  ASSERT_GT(p.width, 150);
  // z rises with x: the left of the pad is dark, the right bright.
  const int mid_y = p.height / 2;
  const auto lum = [](std::uint32_t c) {
    return luminance(
        {static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8), static_cast<std::uint8_t>(c)});
  };
  EXPECT_LT(lum(p.at(30, mid_y)), lum(p.at(140, mid_y)));

  write_surface_height_map_png(
      dir / "surface.png", [](double x, double) { return x / 2; }, options, 1.0);
  const Picture s = decode(dir / "surface.png");
  EXPECT_LT(lum(s.at(30, mid_y)), lum(s.at(140, mid_y)));
  // Iso-height lines every millimetre of z: 7.5 mm of S over the pad's width, so some dark pixels.
  EXPECT_GT(s.count([](int r, int g, int b) { return r + g + b < 150; }), 50u);

  // A surface that throws is drawn grey where it throws.
  write_surface_height_map_png(
      dir / "partial.png",
      [](double x, double) {
        if (x > 0) throw InvalidInput("undefined");
        return 0.0;
      },
      options, 0.0);
  EXPECT_GT(decode(dir / "partial.png").count([](int r, int g, int b) { return r == 160 && g == 160 && b == 160; }),
            1000u);

  HeightMapOptions bad = options;
  bad.z_max_mm = bad.z_min_mm;
  EXPECT_THROW_NAMING(write_points_height_map_png(dir / "bad.png", points, bad), InvalidInput, "bad.png",
                      "z_min < z_max");
  points.emplace_back(0, std::nan(""), 0);
  EXPECT_THROW_NAMING(write_points_height_map_png(dir / "bad.png", points, options), InvalidInput, "bad.png",
                      "point 2091", "not finite");
  EXPECT_THROW_NAMING(write_surface_height_map_png(dir / "bad.png", {}, options), InvalidInput, "bad.png",
                      "needs a height function");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

TEST(MeshViews, PaintersAlgorithmHidesMarkersBehindTheMesh) {
  const auto dir = testing::fresh_temp_dir();
  const TriangleMesh mesh = cube(10);
  MeshRenderOptions options;
  options.views = {{"front", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}};  // viewer on +z
  options.view_size_px = 200;
  const auto red = [](int r, int g, int b) { return r > 200 && g < 60 && b < 60; };

  options.markers = {{Eigen::Vector3d(0, 0, 10), Eigen::Vector3d::UnitZ(), Rgb{230, 20, 20}, ""}};
  write_mesh_views_png(dir / "front.png", mesh, options);
  const Picture front = decode(dir / "front.png");
  EXPECT_EQ(front.width, 200);
  EXPECT_GT(front.count(red), 30u) << "a marker on the visible face shows";
  // The cube covers the middle of the panel in the mesh colour, shaded.
  EXPECT_GT(front.count([](int r, int g, int b) { return b > r && b > 60 && !(r > 240 && g > 240); }), 5000u);

  options.markers = {{Eigen::Vector3d(0, 0, -10), -Eigen::Vector3d::UnitZ(), Rgb{230, 20, 20}, ""}};
  write_mesh_views_png(dir / "back.png", mesh, options);
  EXPECT_EQ(decode(dir / "back.png").count(red), 0u) << "a marker on the hidden face is covered";

  // Three default views side by side, one scale.
  MeshRenderOptions three;
  three.view_size_px = 120;
  write_mesh_views_png(dir / "three.png", mesh, three);
  const Picture p = decode(dir / "three.png");
  EXPECT_EQ(p.width, 360);
  EXPECT_EQ(tip_frame_views().size(), 3u);

  EXPECT_THROW_NAMING(write_mesh_views_png(dir / "bad.png", TriangleMesh{}, three), InvalidInput, "bad.png",
                      "without triangles");
  TriangleMesh broken = mesh;
  broken.faces.push_back({0, 1, 99});
  EXPECT_THROW_NAMING(write_mesh_views_png(dir / "bad.png", broken, three), InvalidInput, "bad.png",
                      "face 12 indexes missing vertex 99");
  MeshRenderOptions skew = three;
  skew.views = {{"skew", Eigen::Vector3d::UnitX(), Eigen::Vector3d(1, 1, 0).normalized()}};
  EXPECT_THROW_NAMING(write_mesh_views_png(dir / "bad.png", mesh, skew), InvalidInput, "bad.png", "view 'skew'");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

TEST(BarChart, BarsAndBadInput) {
  const auto dir = testing::fresh_temp_dir();
  BarChart chart;
  chart.title = "t";
  chart.groups = {"a", "b", "c"};
  chart.series = {"designed", "flat"};
  chart.values = {{1.0, 2.0, std::nan("")}, {0.5, 0.0, 3.0}};
  write_bar_chart_png(dir / "chart.png", chart, 400, 240);
  const Picture p = decode(dir / "chart.png");
  EXPECT_EQ(p.width, 400);
  EXPECT_EQ(p.height, 240);
  // The first series' colour (dark blue) covers a visible area.
  EXPECT_GT(p.count([](int r, int g, int b) { return r < 60 && g > 80 && g < 110 && b > 150; }), 500u);
  chart.values[0].pop_back();
  EXPECT_THROW_NAMING(write_bar_chart_png(dir / "bad.png", chart), InvalidInput, "bad.png", "row has the wrong length");
  chart.values[0] = {1.0, -2.0, 0.0};
  EXPECT_THROW_NAMING(write_bar_chart_png(dir / "bad.png", chart), InvalidInput, "bad.png", "finite and >= 0");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

TEST(BarChart, ReferenceLineIsDrawnAndRaisesTheAxis) {
  const auto dir = testing::fresh_temp_dir();
  BarChart chart;
  chart.groups = {"a", "b"};
  chart.series = {"designed", "flat"};
  chart.values = {{10.0, 20.0}, {5.0, std::nan("")}};
  const auto dark_red = [](int r, int g, int b) { return r > 140 && r < 200 && g < 60 && b < 60; };
  write_bar_chart_png(dir / "plain.png", chart, 400, 240);
  EXPECT_EQ(decode(dir / "plain.png").count(dark_red), 0u);
  // The cap above every bar: drawn dashed in dark red across the plot, so the axis reaches it.
  chart.lines = {{30.0, "cap"}};
  write_bar_chart_png(dir / "line.png", chart, 400, 240);
  const Picture p = decode(dir / "line.png");
  EXPECT_GT(p.count(dark_red), 100u);
  // The tallest bar (20 of 30) no longer reaches the top gridline: fewer blue pixels than without the line.
  const auto blue = [](int r, int g, int b) { return r < 60 && g > 80 && g < 110 && b > 150; };
  EXPECT_LT(p.count(blue), decode(dir / "plain.png").count(blue));
  // A fixed axis top (fractions).
  BarChart fractions = chart;
  fractions.lines.clear();
  fractions.values = {{0.5, 0.25}, {1.0, 0.0}};
  fractions.y_max = 1;
  EXPECT_NO_THROW(write_bar_chart_png(dir / "fractions.png", fractions, 400, 240));
  chart.lines = {{-1.0, "bad"}};
  EXPECT_THROW(write_bar_chart_png(dir / "bad.png", chart), InvalidInput);
  chart.lines = {{std::nan(""), "bad"}};
  EXPECT_THROW(write_bar_chart_png(dir / "bad.png", chart), InvalidInput);
  chart.lines.clear();
  chart.y_max = -1;
  EXPECT_THROW(write_bar_chart_png(dir / "bad.png", chart), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
}

}  // namespace
}  // namespace tipforge
