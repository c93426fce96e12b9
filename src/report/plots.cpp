#include "tipforge/report/plots.hpp"

#include "cairo_util.hpp"

#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace tipforge {
namespace {

// Rendering, numbers and text are the report module's (cairo_util.hpp).
using report_detail::ColourBarLayout;
using report_detail::draw_colour_bar;
using report_detail::draw_label;
using report_detail::render_image;
using report_detail::short_number;

bool is_svg(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".svg";
}

}  // namespace

ResidualColor residual_color(double residual_mm, double max_abs_mm) {
  const double s = std::clamp(residual_mm / max_abs_mm, -1.0, 1.0);
  const auto fade = [](double t) { return static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - t))); };
  // Diverging blue–white–red; the saturated ends are not pure primaries so grey-scale prints still
  // separate sign from magnitude.
  if (s >= 0) return {255, fade(0.85 * s), fade(0.9 * s)};
  return {fade(0.9 * -s), fade(0.7 * -s), 255};
}

void write_elbow_plot(const std::filesystem::path& path, const std::vector<double>& w, int chosen_k,
                      const ElbowPlotOptions& options) {
  if (w.empty()) throw InvalidInput(path.string() + ": elbow plot needs at least one W(K) value");
  if (chosen_k < 1 || chosen_k > static_cast<int>(w.size())) {
    throw InvalidInput(path.string() + ": chosen K = " + std::to_string(chosen_k) + " is outside 1.." +
                       std::to_string(w.size()));
  }
  for (double v : w) {
    if (!std::isfinite(v)) throw InvalidInput(path.string() + ": W(K) values must be finite");
  }
  const double width = options.width_pt;
  const double height = options.height_pt;
  render_image(path, width, height, is_svg(path), [&](cairo_t* cr) {
    const double left = 70, right = 20, top = 40, bottom = 50;
    const double plot_w = width - left - right;
    const double plot_h = height - top - bottom;
    const double w_max = std::max(*std::max_element(w.begin(), w.end()), 1e-12);
    const int n = static_cast<int>(w.size());
    const auto px = [&](int k) { return left + (n == 1 ? 0.5 : (k - 1.0) / (n - 1.0)) * plot_w; };
    const auto py = [&](double v) { return top + plot_h * (1.0 - v / (1.1 * w_max)); };

    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_label(cr, width / 2, 24, options.title, 14, 0.5);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, left, top, plot_w, plot_h);
    cairo_stroke(cr);
    for (int k = 1; k <= n; ++k) {
      draw_label(cr, px(k), top + plot_h + 18, std::to_string(k), 11, 0.5);
    }
    draw_label(cr, left + plot_w / 2, height - 10, "K (number of contact primitives)", 12, 0.5);
    for (int i = 0; i <= 4; ++i) {
      const double v = 1.1 * w_max * i / 4.0;
      draw_label(cr, left - 6, py(v), short_number(v, 3), 10, 1.0, 0.5);
    }
    draw_label(cr, 8, top - 10, "W (mm\xc2\xb2)", 11);

    cairo_set_source_rgb(cr, 0.12, 0.35, 0.7);
    cairo_set_line_width(cr, 2);
    for (int k = 1; k <= n; ++k) {
      const double x = px(k);
      const double y = py(w[static_cast<std::size_t>(k - 1)]);
      if (k == 1) {
        cairo_move_to(cr, x, y);
      } else {
        cairo_line_to(cr, x, y);
      }
    }
    cairo_stroke(cr);
    for (int k = 1; k <= n; ++k) {
      cairo_arc(cr, px(k), py(w[static_cast<std::size_t>(k - 1)]), 3.5, 0, 2 * pi);
      cairo_fill(cr);
    }
    const double cx = px(chosen_k);
    const double cy = py(w[static_cast<std::size_t>(chosen_k - 1)]);
    cairo_set_source_rgb(cr, 0.85, 0.2, 0.1);
    cairo_arc(cr, cx, cy, 7, 0, 2 * pi);
    cairo_set_line_width(cr, 2);
    cairo_stroke(cr);
    draw_label(cr, cx + 10, cy - 10, "chosen K = " + std::to_string(chosen_k), 12);
  });
}

namespace {

/// The pad's grey rectangle with one dot per residual; pad x to the right, pad y up (the image's
/// y grows downward). (x0, y0): the pad's top-left corner, px.
void draw_residual_dots(cairo_t* cr, const HeatMap& map, const HeatMapOptions& options, double x0, double y0) {
  const double s = options.pixels_per_mm;
  const double pad_px_w = map.pad_width_mm * s;
  const double pad_px_h = map.pad_length_mm * s;
  cairo_set_source_rgb(cr, 0.93, 0.93, 0.93);
  cairo_rectangle(cr, x0, y0, pad_px_w, pad_px_h);
  cairo_fill(cr);
  const double r = std::max(options.dot_radius_mm * s, 0.75);
  for (std::size_t i = 0; i < map.xy.size(); ++i) {
    const ResidualColor c = residual_color(map.residual_mm[i], options.max_abs_mm);
    cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
    const double px = x0 + (map.xy[i].x() + map.pad_width_mm / 2) * s;
    const double py = y0 + (map.pad_length_mm / 2 - map.xy[i].y()) * s;
    cairo_arc(cr, px, py, r, 0, 2 * pi);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, pad_px_w, pad_px_h);
  cairo_stroke(cr);
}

/// The residual colour bar of height `bh` px at (bx, by) with five ticks in mm.
void draw_residual_colour_bar(cairo_t* cr, double max_abs_mm, double bx, double by, double bh) {
  const ColourBarLayout bar{bx, by, 16.0, bh, 0.5, 14.0};
  draw_colour_bar(
      cr, bar,
      [&](cairo_t* c, double f) {
        const ResidualColor colour = residual_color(max_abs_mm * (1.0 - 2.0 * f), max_abs_mm);
        cairo_set_source_rgb(c, colour.r / 255.0, colour.g / 255.0, colour.b / 255.0);
      },
      [&](int i) {
        // The ends saturate: residuals beyond the scale get the end colours.
        // ASCII: not every machine's sans-serif font has the "≥" glyph.
        const std::string end = i == 0 ? ">= " : (i == 4 ? "<= " : "");
        return end + short_number(max_abs_mm * (1.0 - i / 2.0), 2);
      },
      "mm");
}

}  // namespace

void write_heat_map_png(const std::filesystem::path& path, const HeatMap& map, const HeatMapOptions& options) {
  if (map.xy.size() != map.residual_mm.size()) {
    throw InvalidInput(path.string() + ": heat map has " + std::to_string(map.xy.size()) + " points but " +
                       std::to_string(map.residual_mm.size()) + " residuals");
  }
  if (!(options.max_abs_mm > 0) || !(options.pixels_per_mm > 0) || !(map.pad_width_mm > 0) ||
      !(map.pad_length_mm > 0)) {
    throw InvalidInput(path.string() + ": heat map scale, resolution and pad size must be positive");
  }
  const double s = options.pixels_per_mm;
  const double margin = 20;
  const double title_h = map.title.empty() ? 0 : 24;
  const double bar_w = 90;
  const double pad_px_w = map.pad_width_mm * s;
  const double pad_px_h = map.pad_length_mm * s;
  const double width = margin + pad_px_w + bar_w;
  const double height = std::max(margin * 2 + title_h + pad_px_h, 220.0);
  render_image(path, width, height, false, [&](cairo_t* cr) {
    const double x0 = margin;
    const double y0 = margin + title_h;
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (!map.title.empty()) draw_label(cr, x0, margin + 4, map.title, 13);
    draw_residual_dots(cr, map, options, x0, y0);
    draw_residual_colour_bar(cr, options.max_abs_mm, x0 + pad_px_w + 18, y0, std::max(pad_px_h, 160.0));
  });
}

}  // namespace tipforge
