#include "tipforge/report/render.hpp"

#include "cairo_util.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <utility>

namespace tipforge {
namespace {

using report_detail::check_cairo;
using report_detail::ColourBarLayout;
using report_detail::draw_colour_bar;
using report_detail::draw_label;
using report_detail::render_png;
using report_detail::short_number;

void set_source(cairo_t* cr, const Rgb& c, double scale = 1.0) {
  cairo_set_source_rgb(cr, std::clamp(scale * c.r / 255.0, 0.0, 1.0), std::clamp(scale * c.g / 255.0, 0.0, 1.0),
                       std::clamp(scale * c.b / 255.0, 0.0, 1.0));
}

void check_height_options(const std::filesystem::path& path, const HeightMapOptions& o) {
  if (!(o.z_max_mm > o.z_min_mm) || !std::isfinite(o.z_min_mm) || !std::isfinite(o.z_max_mm)) {
    throw InvalidInput(path.string() + ": height map scale needs finite z_min < z_max (got " +
                       short_number(o.z_min_mm, 6) + ", " + short_number(o.z_max_mm, 6) + ")");
  }
  if (!(o.pad_width_mm > 0) || !(o.pad_length_mm > 0) || !(o.pixels_per_mm > 0) || !(o.dot_radius_mm >= 0) ||
      !std::isfinite(o.pad_width_mm) || !std::isfinite(o.pad_length_mm) || !std::isfinite(o.pixels_per_mm)) {
    throw InvalidInput(path.string() + ": height map pad size and resolution must be positive and finite");
  }
  if (o.pad_width_mm * o.pixels_per_mm > 8000 || o.pad_length_mm * o.pixels_per_mm > 8000) {
    throw InvalidInput(path.string() + ": height map would be wider than 8000 pixels");
  }
}

/// Geometry of a height map picture: pad rectangle and colour bar.
struct HeightMapLayout {
  double x0 = 0, y0 = 0;        // pad's top-left corner, pixels
  double pad_w = 0, pad_h = 0;  // pad size, pixels
  int width = 0, height = 0;    // image size
};

HeightMapLayout height_map_layout(const HeightMapOptions& o) {
  HeightMapLayout layout;
  const double margin = 10;
  const double title_h = o.title.empty() ? 0 : 22;
  layout.pad_w = std::round(o.pad_width_mm * o.pixels_per_mm);
  layout.pad_h = std::round(o.pad_length_mm * o.pixels_per_mm);
  layout.x0 = margin;
  layout.y0 = margin + title_h;
  const double bar_w = o.color_bar ? 74 : 0;
  layout.width = static_cast<int>(std::ceil(2 * margin + layout.pad_w + bar_w));
  layout.height = static_cast<int>(std::ceil(layout.y0 + layout.pad_h + margin + (o.color_bar ? 14 : 0)));
  layout.height = std::max(layout.height, o.color_bar ? 150 : 0);
  return layout;
}

void draw_height_frame(cairo_t* cr, const HeightMapLayout& l, const HeightMapOptions& o) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!o.title.empty()) draw_label(cr, l.x0, 10, o.title, 12, 0.0, 1.0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, l.x0 + 0.5, l.y0 + 0.5, l.pad_w - 1, l.pad_h - 1);
  cairo_stroke(cr);
  if (!o.color_bar) return;
  const ColourBarLayout bar{l.x0 + l.pad_w + 14, l.y0, 14.0, std::max(l.pad_h, 110.0), 0.6, 12.0};
  const double span = o.z_max_mm - o.z_min_mm;
  draw_colour_bar(
      cr, bar,
      [&](cairo_t* c, double f) { set_source(c, height_color(o.z_max_mm - span * f, o.z_min_mm, o.z_max_mm)); },
      [&](int i) { return short_number(o.z_max_mm - span * i / 4.0, 3); }, "z, mm");
}

/// Image surface pixels are premultiplied ARGB in native-endian 32-bit words.
std::uint32_t argb(const Rgb& c) {
  return 0xff000000u | (static_cast<std::uint32_t>(c.r) << 16) | (static_cast<std::uint32_t>(c.g) << 8) |
         static_cast<std::uint32_t>(c.b);
}

Eigen::Vector3d to_screen(const Eigen::Vector3d& p, const MeshView& view, const Eigen::Vector3d& toward_viewer) {
  return {p.dot(view.right), p.dot(view.up), p.dot(toward_viewer)};
}

/// A nice scale bar length (1, 2 or 5 × 10^k mm) near `target_mm`.
double nice_length(double target_mm) {
  const double p = std::pow(10.0, std::floor(std::log10(target_mm)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= target_mm) return m * p;
  }
  return p;
}

constexpr std::size_t npos = static_cast<std::size_t>(-1);

/// An edge drawn as a line: a crease (adjacent face normals differ by more than the feature angle)
/// or a boundary edge (one face).
struct FeatureEdge {
  std::size_t a = 0, b = 0;                      ///< vertex indices
  std::array<std::size_t, 2> faces{npos, npos};  ///< adjacent faces (second npos on a boundary)
};

std::vector<FeatureEdge> feature_edges(const TriangleMesh& mesh, double angle_deg) {
  std::map<std::pair<int, int>, FeatureEdge> by_key;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      int u = mesh.faces[f][static_cast<std::size_t>(c)];
      int v = mesh.faces[f][static_cast<std::size_t>((c + 1) % 3)];
      if (u > v) std::swap(u, v);
      FeatureEdge& edge = by_key[{u, v}];
      edge.a = static_cast<std::size_t>(u);
      edge.b = static_cast<std::size_t>(v);
      if (edge.faces[0] == npos) {
        edge.faces[0] = f;
      } else if (edge.faces[1] == npos) {
        edge.faces[1] = f;
      }
    }
  }
  const double cos_limit = std::cos(angle_deg * pi / 180.0);
  std::vector<FeatureEdge> edges;
  for (const auto& [key, edge] : by_key) {
    if (edge.faces[1] == npos) {
      edges.push_back(edge);
      continue;
    }
    const Eigen::Vector3d n0 = face_normal(mesh, edge.faces[0]);
    const Eigen::Vector3d n1 = face_normal(mesh, edge.faces[1]);
    if (n0.dot(n1) < cos_limit) edges.push_back(edge);
  }
  return edges;
}

}  // namespace

Rgb height_color(double z_mm, double z_min_mm, double z_max_mm) {
  static constexpr std::array<std::array<double, 3>, 9> stops = {{{68, 1, 84},
                                                                  {71, 44, 122},
                                                                  {59, 82, 139},
                                                                  {44, 114, 142},
                                                                  {33, 145, 140},
                                                                  {39, 173, 129},
                                                                  {92, 200, 99},
                                                                  {170, 220, 50},
                                                                  {253, 231, 37}}};
  double s = (z_mm - z_min_mm) / (z_max_mm - z_min_mm);
  if (!std::isfinite(s)) s = 0.5;
  s = std::clamp(s, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), stops.size() - 2);
  const double t = s - static_cast<double>(i);
  const auto mix = [&](std::size_t c) {
    return static_cast<std::uint8_t>(std::lround((1 - t) * stops[i][c] + t * stops[i + 1][c]));
  };
  return {mix(0), mix(1), mix(2)};
}

void write_points_height_map_png(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& points_f,
                                 const HeightMapOptions& options) {
  check_height_options(path, options);
  for (std::size_t i = 0; i < points_f.size(); ++i) {
    if (!points_f[i].allFinite()) {
      throw InvalidInput(path.string() + ": point " + std::to_string(i) + " of the height map is not finite");
    }
  }
  const HeightMapLayout l = height_map_layout(options);
  std::vector<std::size_t> order(points_f.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return points_f[a].z() > points_f[b].z(); });
  render_png(path, l.width, l.height, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.94, 0.94, 0.94);
    cairo_rectangle(cr, l.x0, l.y0, l.pad_w, l.pad_h);
    cairo_fill(cr);
    cairo_save(cr);
    cairo_rectangle(cr, l.x0, l.y0, l.pad_w, l.pad_h);
    cairo_clip(cr);
    const double s = options.pixels_per_mm;
    const double r = std::max(options.dot_radius_mm * s, 0.75);
    for (std::size_t i : order) {
      const Eigen::Vector3d& p = points_f[i];
      set_source(cr, height_color(p.z(), options.z_min_mm, options.z_max_mm));
      cairo_arc(cr, l.x0 + (p.x() + options.pad_width_mm / 2) * s, l.y0 + (options.pad_length_mm / 2 - p.y()) * s, r, 0,
                2 * pi);
      cairo_fill(cr);
    }
    cairo_restore(cr);
    draw_height_frame(cr, l, options);
  });
}

void write_surface_height_map_png(const std::filesystem::path& path,
                                  const std::function<double(double, double)>& height, const HeightMapOptions& options,
                                  double contour_step_mm) {
  check_height_options(path, options);
  if (!height) throw InvalidInput(path.string() + ": surface height map needs a height function");
  if (!(contour_step_mm >= 0) || !std::isfinite(contour_step_mm)) {
    throw InvalidInput(path.string() + ": contour step must be finite and >= 0 mm");
  }
  const HeightMapLayout l = height_map_layout(options);
  const int pw = static_cast<int>(l.pad_w);
  const int ph = static_cast<int>(l.pad_h);
  // Heights at the pixel centres, NaN where the surface is undefined.
  std::vector<double> z(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph));
  for (int row = 0; row < ph; ++row) {
    const double y = options.pad_length_mm / 2 - (row + 0.5) / options.pixels_per_mm;
    for (int col = 0; col < pw; ++col) {
      const double x = -options.pad_width_mm / 2 + (col + 0.5) / options.pixels_per_mm;
      double value = std::nan("");
      try {
        value = height(x, y);
      } catch (const Error&) {
        value = std::nan("");
      }
      z[static_cast<std::size_t>(row) * static_cast<std::size_t>(pw) + static_cast<std::size_t>(col)] = value;
    }
  }
  const auto at = [&](int row, int col) {
    return z[static_cast<std::size_t>(row) * static_cast<std::size_t>(pw) + static_cast<std::size_t>(col)];
  };
  const auto band = [&](double v) { return std::floor(v / contour_step_mm); };
  render_png(path, l.width, l.height, [&](cairo_t* cr) {
    report_detail::CairoSurface image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, pw, ph));
    check_cairo(cairo_surface_status(image.get()), path);
    cairo_surface_flush(image.get());
    unsigned char* data = cairo_image_surface_get_data(image.get());
    const int stride = cairo_image_surface_get_stride(image.get());
    for (int row = 0; row < ph; ++row) {
      auto* line = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(row) * stride);
      for (int col = 0; col < pw; ++col) {
        const double v = at(row, col);
        if (!std::isfinite(v)) {
          line[col] = argb({160, 160, 160});
          continue;
        }
        Rgb c = height_color(v, options.z_min_mm, options.z_max_mm);
        bool contour = false;
        if (contour_step_mm > 0) {
          const double b = band(v);
          if (col + 1 < pw && std::isfinite(at(row, col + 1)) && band(at(row, col + 1)) != b) contour = true;
          if (row + 1 < ph && std::isfinite(at(row + 1, col)) && band(at(row + 1, col)) != b) contour = true;
        }
        if (contour)
          c = {static_cast<std::uint8_t>(c.r * 0.45), static_cast<std::uint8_t>(c.g * 0.45),
               static_cast<std::uint8_t>(c.b * 0.45)};
        line[col] = argb(c);
      }
    }
    cairo_surface_mark_dirty(image.get());
    cairo_set_source_surface(cr, image.get(), l.x0, l.y0);
    cairo_paint(cr);
    draw_height_frame(cr, l, options);
  });
}

std::vector<MeshView> tip_frame_views() {
  return {{"front (pad, from +y)", -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
          {"side (from +x)", Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
          {"top (from +z)", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}};
}

namespace {

void check_mesh_views_input(const std::filesystem::path& path, const TriangleMesh& mesh,
                            const std::vector<MeshView>& views, const MeshRenderOptions& options) {
  if (mesh.faces.empty()) throw InvalidInput(path.string() + ": cannot render a mesh without triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InvalidInput(path.string() + ": vertex " + std::to_string(i) + " is not finite");
    }
  }
  const int n_vertices = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int v : mesh.faces[f]) {
      if (v < 0 || v >= n_vertices) {
        throw InvalidInput(path.string() + ": face " + std::to_string(f) + " indexes missing vertex " +
                           std::to_string(v));
      }
    }
  }
  for (const MeshView& view : views) {
    if (std::abs(view.right.norm() - 1) > 1e-6 || std::abs(view.up.norm() - 1) > 1e-6 ||
        std::abs(view.right.dot(view.up)) > 1e-6) {
      throw InvalidInput(path.string() + ": view '" + view.name + "' needs unit, orthogonal right and up directions");
    }
  }
  if (options.view_size_px < 32 || options.view_size_px > 4000) {
    throw InvalidInput(path.string() + ": view size must be 32 … 4000 pixels");
  }
}

/// The fixed layout of the mesh views picture.
struct ViewsLayout {
  double panel = 0;       ///< square panel size, pixels
  double title_h = 0;     ///< title band height, pixels
  double caption_h = 20;  ///< band above each view for its name, pixels
  double margin = 14;     ///< panel margin, pixels
  double extent = 1e-9;   ///< largest screen extent of the mesh over the views, mm
  double scale = 0;       ///< pixels per mm, the same in every panel
};

// One scale for every panel: the largest screen extent over the views fits a panel.
ViewsLayout views_layout(const TriangleMesh& mesh, const std::vector<MeshView>& views,
                         const MeshRenderOptions& options) {
  ViewsLayout layout;
  layout.panel = options.view_size_px;
  layout.title_h = options.title.empty() ? 0 : 24;
  for (const MeshView& view : views) {
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector3d& v : mesh.vertices) box.extend(Eigen::Vector2d(v.dot(view.right), v.dot(view.up)));
    layout.extent = std::max({layout.extent, box.sizes().x(), box.sizes().y()});
  }
  layout.scale = (layout.panel - 2 * layout.margin - layout.caption_h) / layout.extent;
  return layout;
}

/// One view's projection: the mesh in screen coordinates and the map to panel pixels.
struct ViewProjection {
  Eigen::Vector3d toward;               ///< direction toward the viewer
  std::vector<Eigen::Vector3d> screen;  ///< vertices as (right, up, toward) coordinates, mm
  double ox = 0;                        ///< panel's left edge, pixels
  Eigen::Vector2d view_centre;          ///< centre of the mesh's screen box, mm
  double cx = 0, cy = 0;                ///< where view_centre lands, pixels
  double scale = 0;                     ///< pixels per mm

  [[nodiscard]] double px(double sx) const { return cx + (sx - view_centre.x()) * scale; }
  [[nodiscard]] double py(double sy) const { return cy - (sy - view_centre.y()) * scale; }
};

ViewProjection project_view(const TriangleMesh& mesh, const MeshView& view, std::size_t index,
                            const ViewsLayout& layout) {
  ViewProjection p;
  p.toward = view.right.cross(view.up);
  p.screen.resize(mesh.vertices.size());
  Eigen::AlignedBox2d box;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    p.screen[i] = to_screen(mesh.vertices[i], view, p.toward);
    box.extend(p.screen[i].head<2>());
  }
  p.ox = layout.panel * static_cast<double>(index);
  const double oy = layout.title_h + layout.caption_h;
  p.view_centre = box.center();
  p.cx = p.ox + layout.panel / 2;
  p.cy = oy + (layout.panel - layout.caption_h) / 2;
  p.scale = layout.scale;
  return p;
}

/// What is drawn, far to near: a face, a marker or a feature edge.
struct DepthItem {
  enum class Kind { face, marker, edge };
  double depth;
  Kind kind;
  std::size_t index;
};

std::vector<DepthItem> depth_sorted_items(const TriangleMesh& mesh, const ViewProjection& p,
                                          const std::vector<MeshMarker>& markers, const std::vector<FeatureEdge>& edges,
                                          double extent) {
  std::vector<DepthItem> items;
  items.reserve(mesh.faces.size() + markers.size() + edges.size());
  std::vector<double> face_depth(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    face_depth[f] = (p.screen[static_cast<std::size_t>(face[0])].z() + p.screen[static_cast<std::size_t>(face[1])].z() +
                     p.screen[static_cast<std::size_t>(face[2])].z()) /
                    3.0;
    items.push_back({face_depth[f], DepthItem::Kind::face, f});
  }
  const double lift = 0.01 * extent;
  for (std::size_t m = 0; m < markers.size(); ++m) {
    const MeshMarker& marker = markers[m];
    const Eigen::Vector3d n = marker.normal.norm() > 0 ? marker.normal.normalized() : Eigen::Vector3d::Zero();
    // Slightly toward the viewer too, so a contact on the silhouette is not lost among its faces.
    items.push_back({(marker.position + lift * n).dot(p.toward) + 3 * lift, DepthItem::Kind::marker, m});
  }
  // A feature edge right after the nearer of its faces: faces in front of it still cover it.
  for (std::size_t e = 0; e < edges.size(); ++e) {
    double depth = face_depth[edges[e].faces[0]];
    if (edges[e].faces[1] != npos) depth = std::max(depth, face_depth[edges[e].faces[1]]);
    items.push_back({depth + 1e-9 * extent, DepthItem::Kind::edge, e});
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const DepthItem& a, const DepthItem& b) { return a.depth < b.depth; });
  return items;
}

void draw_face(cairo_t* l, const TriangleMesh& mesh, std::size_t f, const MeshView& view, const ViewProjection& p,
               const MeshRenderOptions& options, const Eigen::Vector3d& light, double ambient) {
  const Eigen::Vector3d n = face_normal(mesh, f);
  const Eigen::Vector3d ns(n.dot(view.right), n.dot(view.up), n.dot(p.toward));
  const double shade = ambient + (1 - ambient) * std::abs(ns.dot(light));
  set_source(l, options.color, shade);
  const auto& face = mesh.faces[f];
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d& s = p.screen[static_cast<std::size_t>(face[static_cast<std::size_t>(c)])];
    if (c == 0) {
      cairo_move_to(l, p.px(s.x()), p.py(s.y()));
    } else {
      cairo_line_to(l, p.px(s.x()), p.py(s.y()));
    }
  }
  cairo_close_path(l);
  cairo_set_antialias(l, CAIRO_ANTIALIAS_NONE);
  cairo_fill(l);
  cairo_set_antialias(l, CAIRO_ANTIALIAS_DEFAULT);
}

void draw_marker(cairo_t* l, const MeshMarker& marker, const MeshView& view, const ViewProjection& p) {
  const Eigen::Vector3d s = to_screen(marker.position, view, p.toward);
  cairo_arc(l, p.px(s.x()), p.py(s.y()), 6, 0, 2 * pi);
  set_source(l, marker.color);
  cairo_fill_preserve(l);
  cairo_set_source_rgb(l, 0, 0, 0);
  cairo_set_line_width(l, 1.5);
  cairo_stroke(l);
  if (!marker.label.empty()) draw_label(l, p.px(s.x()) + 9, p.py(s.y()) - 7, marker.label, 12);
}

// The depth-ordered items go to a layer at twice the resolution, triangles without antialiasing
// (no seams between neighbours, and fast), then the layer is scaled down onto the panel, which
// smooths the edges.
constexpr int supersample = 2;

report_detail::CairoSurface draw_view_layer(const std::filesystem::path& path, const TriangleMesh& mesh,
                                            const MeshView& view, const ViewProjection& p,
                                            const std::vector<FeatureEdge>& edges, const ViewsLayout& layout,
                                            const MeshRenderOptions& options) {
  const Eigen::Vector3d light = options.light.normalized();
  const double ambient = std::clamp(options.ambient, 0.0, 1.0);
  const std::vector<DepthItem> items = depth_sorted_items(mesh, p, options.markers, edges, layout.extent);
  const int layer_px = static_cast<int>(layout.panel) * supersample;
  report_detail::CairoSurface layer(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layer_px, layer_px));
  check_cairo(cairo_surface_status(layer.get()), path);
  report_detail::CairoContext lc(cairo_create(layer.get()));
  cairo_t* l = lc.get();
  cairo_select_font_face(l, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_scale(l, supersample, supersample);
  cairo_translate(l, -p.ox, -layout.title_h);
  for (const DepthItem& item : items) {
    if (item.kind == DepthItem::Kind::edge) {
      const Eigen::Vector3d& a = p.screen[edges[item.index].a];
      const Eigen::Vector3d& b = p.screen[edges[item.index].b];
      set_source(l, options.color, 0.3);
      cairo_set_line_width(l, 0.9);
      cairo_move_to(l, p.px(a.x()), p.py(a.y()));
      cairo_line_to(l, p.px(b.x()), p.py(b.y()));
      cairo_stroke(l);
    } else if (item.kind == DepthItem::Kind::face) {
      draw_face(l, mesh, item.index, view, p, options, light, ambient);
    } else {
      draw_marker(l, options.markers[item.index], view, p);
    }
  }
  check_cairo(cairo_status(l), path);
  return layer;
}

void draw_segments(cairo_t* cr, const std::vector<MeshSegment>& segments, const MeshView& view,
                   const ViewProjection& p) {
  for (const MeshSegment& segment : segments) {
    const Eigen::Vector3d a = to_screen(segment.a, view, p.toward);
    const Eigen::Vector3d b = to_screen(segment.b, view, p.toward);
    set_source(cr, segment.color);
    cairo_set_line_width(cr, 1.5);
    if (segment.dashed) {
      const std::array<double, 2> dash = {6.0, 4.0};
      cairo_set_dash(cr, dash.data(), 2, 0);
    }
    cairo_move_to(cr, p.px(a.x()), p.py(a.y()));
    cairo_line_to(cr, p.px(b.x()), p.py(b.y()));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

// The view's name, the scale bar and the separator to the previous panel.
void draw_view_frame(cairo_t* cr, const MeshView& view, std::size_t index, const ViewProjection& p,
                     const ViewsLayout& layout, bool show_scale) {
  const double ox = p.ox;
  const double title_h = layout.title_h;
  cairo_set_source_rgb(cr, 0, 0, 0);
  draw_label(cr, ox + 8, title_h + 6, view.name, 12, 0.0, 1.0);
  if (show_scale) {
    const double bar_mm = nice_length(0.25 * (layout.panel - 2 * layout.margin) / layout.scale);
    const double x1 = ox + layout.margin;
    const double y1 = title_h + layout.panel - 10;
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, x1, y1);
    cairo_line_to(cr, x1 + bar_mm * layout.scale, y1);
    cairo_stroke(cr);
    draw_label(cr, x1 + bar_mm * layout.scale + 6, y1, short_number(bar_mm, 3) + " mm", 11, 0.0, 0.5);
  }
  if (index > 0) {
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, ox + 0.5, title_h);
    cairo_line_to(cr, ox + 0.5, title_h + layout.panel);
    cairo_stroke(cr);
  }
}

void draw_view(cairo_t* cr, const std::filesystem::path& path, const TriangleMesh& mesh, const MeshView& view,
               std::size_t index, const std::vector<FeatureEdge>& edges, const ViewsLayout& layout,
               const MeshRenderOptions& options) {
  const ViewProjection p = project_view(mesh, view, index, layout);
  report_detail::CairoSurface layer = draw_view_layer(path, mesh, view, p, edges, layout, options);
  cairo_surface_flush(layer.get());
  cairo_save(cr);
  cairo_rectangle(cr, p.ox, layout.title_h, layout.panel, layout.panel);
  cairo_clip(cr);
  cairo_save(cr);
  cairo_translate(cr, p.ox, layout.title_h);
  cairo_scale(cr, 1.0 / supersample, 1.0 / supersample);
  cairo_set_source_surface(cr, layer.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  draw_segments(cr, options.segments, view, p);
  cairo_restore(cr);
  draw_view_frame(cr, view, index, p, layout, options.show_scale);
}

}  // namespace

void write_mesh_views_png(const std::filesystem::path& path, const TriangleMesh& mesh,
                          const MeshRenderOptions& options) {
  const std::vector<MeshView> views = options.views.empty() ? tip_frame_views() : options.views;
  check_mesh_views_input(path, mesh, views, options);
  const ViewsLayout layout = views_layout(mesh, views, options);
  const std::vector<FeatureEdge> edges =
      options.feature_angle_deg > 0 ? feature_edges(mesh, options.feature_angle_deg) : std::vector<FeatureEdge>{};
  const int width = static_cast<int>(layout.panel * static_cast<double>(views.size()));
  const int height = static_cast<int>(layout.panel + layout.title_h);
  render_png(path, width, height, [&](cairo_t* cr) {
    if (!options.title.empty()) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      draw_label(cr, 10, 8, options.title, 13, 0.0, 1.0);
    }
    for (std::size_t vi = 0; vi < views.size(); ++vi) draw_view(cr, path, mesh, views[vi], vi, edges, layout, options);
  });
}

namespace {

/// The top of a bar chart's axis: the chart's y_max, else the largest value or line rounded up to
/// a 1-2-5 step. \throws InvalidInput for mismatched sizes or bad values
double bar_chart_top(const std::filesystem::path& path, const BarChart& chart, int width_px, int height_px) {
  if (chart.groups.empty() || chart.series.empty() || chart.values.size() != chart.series.size()) {
    throw InvalidInput(path.string() + ": bar chart needs groups and one row of values per series");
  }
  if (width_px < 100 || height_px < 100 || width_px > 8000 || height_px > 8000) {
    throw InvalidInput(path.string() + ": bar chart size must be 100 … 8000 pixels");
  }
  if (!std::isfinite(chart.y_max) || chart.y_max < 0) {
    throw InvalidInput(path.string() + ": bar chart y_max must be finite and >= 0");
  }
  double top = 0;
  for (const std::vector<double>& row : chart.values) {
    if (row.size() != chart.groups.size()) throw InvalidInput(path.string() + ": bar chart row has the wrong length");
    for (double v : row) {
      if (std::isnan(v)) continue;
      if (!std::isfinite(v) || v < 0) throw InvalidInput(path.string() + ": bar values must be finite and >= 0");
      top = std::max(top, v);
    }
  }
  for (const BarChartLine& line : chart.lines) {
    if (!std::isfinite(line.value) || line.value < 0) {
      throw InvalidInput(path.string() + ": bar chart line values must be finite and >= 0");
    }
    top = std::max(top, line.value);
  }
  if (chart.y_max > 0) return std::max(chart.y_max, top);
  return top > 0 ? nice_length(top) * std::ceil(top / nice_length(top) - 1e-9) : 1.0;
}

/// Where a bar chart's plot sits in the picture, pixels.
struct BarLayout {
  double left = 62;
  double title_h = 10;
  double w = 0;
  double h = 0;
  double top = 1;  ///< value at the top of the axis
  [[nodiscard]] double y(double v) const { return title_h + h * (1 - v / top); }
};

void draw_bar_axes(cairo_t* cr, const BarChart& chart, const BarLayout& l) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!chart.title.empty()) draw_label(cr, l.left, 8, chart.title, 13, 0.0, 1.0);
  cairo_set_line_width(cr, 1);
  for (int i = 0; i <= 4; ++i) {
    const double v = l.top * i / 4.0;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, l.left, l.y(v) + 0.5);
    cairo_line_to(cr, l.left + l.w, l.y(v) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_label(cr, l.left - 6, l.y(v), short_number(v, 3), 10, 1.0, 0.5);
  }
  cairo_save(cr);
  cairo_translate(cr, 14, l.title_h + l.h / 2);
  cairo_rotate(cr, -pi / 2);
  draw_label(cr, 0, 0, chart.y_label, 11, 0.5, 0.0);
  cairo_restore(cr);
}

const std::array<Rgb, 4> bar_palette = {{{31, 95, 168}, {190, 190, 190}, {214, 120, 40}, {90, 160, 90}}};

void draw_bars(cairo_t* cr, const BarChart& chart, const BarLayout& l) {
  const double group_w = l.w / static_cast<double>(chart.groups.size());
  const double bar_w = 0.8 * group_w / static_cast<double>(chart.series.size());
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const double gx = l.left + group_w * static_cast<double>(g) + 0.1 * group_w;
    for (std::size_t k = 0; k < chart.series.size(); ++k) {
      const double v = chart.values[k][g];
      if (std::isnan(v)) continue;
      set_source(cr, bar_palette[k % bar_palette.size()]);
      cairo_rectangle(cr, gx + bar_w * static_cast<double>(k), l.y(v), bar_w - 1, l.y(0) - l.y(v));
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_label(cr, gx + 0.4 * group_w, l.title_h + l.h + 14, chart.groups[g], 10, 0.5, 0.0);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, l.left, l.y(0) + 0.5);
  cairo_line_to(cr, l.left + l.w, l.y(0) + 0.5);
  cairo_stroke(cr);
}

/// The reference lines, dashed and dark red across the plot, labelled at the right end.
void draw_bar_lines(cairo_t* cr, const BarChart& chart, const BarLayout& l) {
  const double dash[] = {6.0, 4.0};
  for (const BarChartLine& line : chart.lines) {
    cairo_set_source_rgb(cr, 0.7, 0.1, 0.1);
    cairo_set_line_width(cr, 1);
    cairo_set_dash(cr, dash, 2, 0);
    const double y = std::round(l.y(line.value)) + 0.5;  // on a pixel row, so the dash stays crisp
    cairo_move_to(cr, l.left, y);
    cairo_line_to(cr, l.left + l.w, y);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (!line.label.empty()) draw_label(cr, l.left + l.w - 4, l.y(line.value) - 3, line.label, 10, 1.0, 1.0);
  }
  cairo_set_line_width(cr, 1);
}

void draw_bar_legend(cairo_t* cr, const BarChart& chart, int height_px, const BarLayout& l) {
  double lx = l.left;
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    set_source(cr, bar_palette[k % bar_palette.size()]);
    cairo_rectangle(cr, lx, height_px - 20, 12, 12);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_label(cr, lx + 16, height_px - 14, chart.series[k], 11, 0.0, 0.5);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, chart.series[k].c_str(), &extents);
    lx += 16 + extents.x_advance + 18;
  }
}

}  // namespace

void write_bar_chart_png(const std::filesystem::path& path, const BarChart& chart, int width_px, int height_px) {
  BarLayout layout;
  layout.top = bar_chart_top(path, chart, width_px, height_px);
  layout.title_h = chart.title.empty() ? 10.0 : 30.0;
  layout.w = width_px - layout.left - 12;
  layout.h = height_px - layout.title_h - 58;
  render_png(path, width_px, height_px, [&](cairo_t* cr) {
    draw_bar_axes(cr, chart, layout);
    draw_bars(cr, chart, layout);
    draw_bar_lines(cr, chart, layout);
    draw_bar_legend(cr, chart, height_px, layout);
  });
}

}  // namespace tipforge
