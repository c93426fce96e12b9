#pragma once
// Private to the report module: RAII for cairo objects, PNG and SVG encoding into an atomic file,
// text.

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

namespace tipforge::report_detail {

struct CairoSurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct CairoContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using CairoSurface = std::unique_ptr<cairo_surface_t, CairoSurfaceDeleter>;
using CairoContext = std::unique_ptr<cairo_t, CairoContextDeleter>;

inline cairo_status_t write_png_chunk(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::ostream*>(closure);
  out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
  return *out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

inline void check_cairo(cairo_status_t status, const std::filesystem::path& path) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw IoError(path.string() + ": cairo failed: " + cairo_status_to_string(status));
  }
}

/// Draws with `draw(cairo_t*)` on a white surface of width × height (points for SVG, pixels for
/// PNG, rounded up) and writes it atomically as SVG when `svg`, else as PNG.
template <typename Draw>
void render_image(const std::filesystem::path& path, double width, double height, bool svg, Draw draw) {
  write_file_atomically(path, [&](std::ostream& out) {
    CairoSurface surface(svg ? cairo_svg_surface_create_for_stream(write_png_chunk, &out, width, height)
                             : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(width)),
                                                          static_cast<int>(std::ceil(height))));
    check_cairo(cairo_surface_status(surface.get()), path);
    {
      CairoContext cr(cairo_create(surface.get()));
      cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_source_rgb(cr.get(), 1, 1, 1);
      cairo_paint(cr.get());
      draw(cr.get());
      check_cairo(cairo_status(cr.get()), path);
    }
    if (svg) {
      cairo_surface_finish(surface.get());
      check_cairo(cairo_surface_status(surface.get()), path);
    } else {
      cairo_surface_flush(surface.get());
      check_cairo(cairo_surface_write_to_png_stream(surface.get(), write_png_chunk, &out), path);
    }
  });
}

/// render_image as PNG of width × height pixels.
template <typename Draw>
void render_png(const std::filesystem::path& path, int width, int height, Draw draw) {
  render_image(path, width, height, false, draw);
}

/// `value` with `digits` significant digits.
inline std::string short_number(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

/// Text at (x, y); align_x 0 left … 1 right, align_y 0 baseline … 1 text height below y (centred at 0.5).
inline void draw_label(cairo_t* cr, double x, double y, const std::string& text, double size, double align_x = 0.0,
                       double align_y = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_move_to(cr, x - align_x * extents.width - extents.x_bearing, y + align_y * extents.height);
  cairo_show_text(cr, text.c_str());
}

/// Where a vertical colour bar goes and how it is drawn (px).
struct ColourBarLayout {
  double x = 0.0;             ///< left edge
  double y = 0.0;             ///< top edge
  double width = 14.0;        ///< bar width
  double height = 110.0;      ///< bar height
  double band_overlap = 0.6;  ///< each of the 64 bands reaches this far into the next, hiding seams
  double caption_gap = 12.0;  ///< caption baseline below the bar's bottom
};

/// A colour bar of 64 bands, top to bottom, each filled after `set_colour(cr, f)` with f in (0, 1)
/// its centre's fraction of the height; a frame; five ticks at f = i / 4 labelled `tick_label(i)`;
/// `caption` below.
template <typename SetColour, typename TickLabel>
void draw_colour_bar(cairo_t* cr, const ColourBarLayout& bar, SetColour set_colour, TickLabel tick_label,
                     const std::string& caption) {
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    set_colour(cr, (i + 0.5) / steps);
    cairo_rectangle(cr, bar.x, bar.y + bar.height * i / steps, bar.width, bar.height / steps + bar.band_overlap);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, bar.x, bar.y, bar.width, bar.height);
  cairo_stroke(cr);
  for (int i = 0; i <= 4; ++i) {
    const double y = bar.y + bar.height * i / 4.0;
    cairo_move_to(cr, bar.x + bar.width, y);
    cairo_line_to(cr, bar.x + bar.width + 4, y);
    cairo_stroke(cr);
    draw_label(cr, bar.x + bar.width + 7, y, tick_label(i), 10, 0.0, 0.5);
  }
  draw_label(cr, bar.x, bar.y + bar.height + bar.caption_gap, caption, 10);
}

}  // namespace tipforge::report_detail
