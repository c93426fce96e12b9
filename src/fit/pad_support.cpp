// The support of a contact primitive on the pad and the printed pad built from it (issue 13).

#include "tipforge/fit/pad_support.hpp"

#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>

namespace tipforge {
namespace {

std::string num(double v) {
  return format_number(v, 5);
}

std::size_t index_of(int i, int j, int nx) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
}

/// Nodes per axis of a grid of `resolution` over `extent` (the τ grid of discretise_surface).
int node_count(double extent, double resolution) {
  return std::max(1, static_cast<int>(std::ceil(extent / resolution - 1e-9))) + 1;
}

void check_grid(const PadSize& pad, double resolution_mm) {
  if (!(std::isfinite(pad.width_mm) && pad.width_mm > 0 && std::isfinite(pad.length_mm) && pad.length_mm > 0)) {
    throw InvalidInput("support: expected a positive pad size, got " + num(pad.width_mm) + " × " + num(pad.length_mm) +
                       " mm");
  }
  if (!(std::isfinite(resolution_mm) && resolution_mm > 0)) {
    throw InvalidInput("support: resolution_mm expected > 0, got " + num(resolution_mm));
  }
  const double nodes = static_cast<double>(node_count(pad.width_mm, resolution_mm)) *
                       static_cast<double>(node_count(pad.length_mm, resolution_mm));
  if (nodes > 4e6) {
    throw InvalidInput("support: resolution_mm = " + num(resolution_mm) + " gives " + num(nodes) +
                       " nodes over the pad (expected at most 4e6; use a coarser resolution)");
  }
}

double smooth_weight(double distance, double falloff) {
  const double t = std::min(distance / falloff, 1.0);
  return 1.0 - t * t * (3.0 - 2.0 * t);
}

/// The harmonic extension of `value` (fixed where `fixed`) over the other nodes of an nx × ny grid:
/// each free node the mean of its in-grid 4-neighbours (so a zero normal derivative at the border).
/// A breadth-first sweep from the fixed nodes gives the start (each node the mean of its neighbours
/// reached before it), successive over-relaxation the rest. By the maximum principle every free
/// value lies within the fixed values' range.
void harmonic_fill(std::vector<double>& value, const std::vector<std::uint8_t>& fixed, int nx, int ny) {
  std::vector<std::uint8_t> known(fixed);
  std::deque<std::size_t> queue;
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    if (fixed[k]) queue.push_back(k);
  }
  if (queue.empty()) return;
  const auto neighbours = [&](std::size_t k, auto&& visit) {
    const int i = static_cast<int>(k % static_cast<std::size_t>(nx));
    const int j = static_cast<int>(k / static_cast<std::size_t>(nx));
    if (i > 0) visit(k - 1);
    if (i + 1 < nx) visit(k + 1);
    if (j > 0) visit(k - static_cast<std::size_t>(nx));
    if (j + 1 < ny) visit(k + static_cast<std::size_t>(nx));
  };
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    neighbours(k, [&](std::size_t n) {
      if (known[n]) return;
      double sum = 0;
      int count = 0;
      neighbours(n, [&](std::size_t m) {
        if (known[m]) sum += value[m], ++count;
      });
      value[n] = sum / count;
      known[n] = 1;
      queue.push_back(n);
    });
  }
  // Over-relaxation factor of the model problem on the longer side; stop when no node moves by
  // more than 1e-7 mm (far below the print grid's resolution).
  const double omega = 2.0 / (1.0 + std::sin(pi / std::max(nx, ny)));
  for (int sweep = 0; sweep < 20000; ++sweep) {
    double change = 0;
    for (std::size_t k = 0; k < value.size(); ++k) {
      if (fixed[k]) continue;
      double sum = 0;
      int count = 0;
      neighbours(k, [&](std::size_t m) { sum += value[m], ++count; });
      const double step = omega * (sum / count - value[k]);
      value[k] += step;
      change = std::max(change, std::abs(step));
    }
    if (change < 1e-7) break;
  }
}

/// The grid cell holding (x, y) on a pad sampled by nx × ny nodes (points off the pad clamp to its
/// border) and the point's bilinear weights (a, b) in it.
struct GridCell {
  int i = 0;
  int j = 0;
  double a = 0.0;
  double b = 0.0;
};

GridCell grid_cell(const PadSize& pad, int nx, int ny, double x, double y) {
  const double fx = std::clamp((x + 0.5 * pad.width_mm) / pad.width_mm, 0.0, 1.0) * (nx - 1);
  const double fy = std::clamp((y + 0.5 * pad.length_mm) / pad.length_mm, 0.0, 1.0) * (ny - 1);
  GridCell cell;
  cell.i = std::min(static_cast<int>(fx), nx - 2);
  cell.j = std::min(static_cast<int>(fy), ny - 2);
  cell.a = fx - cell.i;
  cell.b = fy - cell.j;
  return cell;
}

/// Bilinear interpolation of per-node values on the support's grid (border values extend).
double bilinear(const PadSupport& grid, const std::vector<double>& values, double x, double y) {
  const int nx = grid.count_x();
  const auto [i, j, a, b] = grid_cell(grid.pad(), nx, grid.count_y(), x, y);
  return (1 - a) * (1 - b) * values[index_of(i, j, nx)] + a * (1 - b) * values[index_of(i + 1, j, nx)] +
         (1 - a) * b * values[index_of(i, j + 1, nx)] + a * b * values[index_of(i + 1, j + 1, nx)];
}

}  // namespace

PadSupport::PadSupport(const PadSize& pad, double resolution_mm, double low_mm, double high_mm)
    : pad_(pad), resolution_mm_(resolution_mm), low_mm_(low_mm), high_mm_(high_mm) {
  check_grid(pad, resolution_mm);
  if (!(std::isfinite(low_mm) && std::isfinite(high_mm) && low_mm <= high_mm)) {
    throw InvalidInput("support: expected a finite height range low_mm <= high_mm, got " + num(low_mm) + " … " +
                       num(high_mm));
  }
  count_x_ = node_count(pad.width_mm, resolution_mm);
  count_y_ = node_count(pad.length_mm, resolution_mm);
  mask_.assign(index_of(0, count_y_, count_x_), 1);
  distance_.assign(mask_.size(), 0.0);
}

PadSupport::PadSupport(const PadSize& pad, double resolution_mm, std::vector<std::uint8_t> mask, double low_mm,
                       double high_mm)
    : PadSupport(pad, resolution_mm, low_mm, high_mm) {
  if (mask.size() != mask_.size()) {
    throw InvalidInput("support: expected a mask of " + std::to_string(count_x_) + " × " + std::to_string(count_y_) +
                       " nodes for the " + num(pad.width_mm) + " × " + num(pad.length_mm) + " mm pad at " +
                       num(resolution_mm) + " mm, got " + std::to_string(mask.size()));
  }
  for (std::uint8_t& m : mask) m = m != 0 ? 1 : 0;
  mask_ = std::move(mask);
  compute_distances();
}

double PadSupport::node_x(int i) const {
  return i == count_x_ - 1 ? 0.5 * pad_.width_mm : -0.5 * pad_.width_mm + pad_.width_mm * i / (count_x_ - 1);
}

double PadSupport::node_y(int j) const {
  return j == count_y_ - 1 ? 0.5 * pad_.length_mm : -0.5 * pad_.length_mm + pad_.length_mm * j / (count_y_ - 1);
}

bool PadSupport::supported(int i, int j) const {
  return mask_[index_of(i, j, count_x_)] != 0;
}

double PadSupport::fraction() const {
  const auto n = std::count(mask_.begin(), mask_.end(), std::uint8_t{1});
  return static_cast<double>(n) / static_cast<double>(mask_.size());
}

void PadSupport::compute_distances() {
  // The nearest supported node of an unsupported node has an unsupported 4-neighbour (a step from it
  // toward the query along the longer axis gets closer), so only such boundary nodes are candidates.
  std::vector<Eigen::Vector2d> boundary;
  for (int j = 0; j < count_y_; ++j) {
    for (int i = 0; i < count_x_; ++i) {
      if (!supported(i, j)) continue;
      const bool edge = (i > 0 && !supported(i - 1, j)) || (i + 1 < count_x_ && !supported(i + 1, j)) ||
                        (j > 0 && !supported(i, j - 1)) || (j + 1 < count_y_ && !supported(i, j + 1));
      if (edge) boundary.emplace_back(node_x(i), node_y(j));
    }
  }
  distance_.assign(mask_.size(), std::numeric_limits<double>::infinity());
  for (int j = 0; j < count_y_; ++j) {
    for (int i = 0; i < count_x_; ++i) {
      const std::size_t k = index_of(i, j, count_x_);
      if (mask_[k]) {
        distance_[k] = 0.0;
        continue;
      }
      const Eigen::Vector2d q(node_x(i), node_y(j));
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& b : boundary) best = std::min(best, (b - q).squaredNorm());
      distance_[k] = std::sqrt(best);
    }
  }
}

double PadSupport::distance_mm(double x, double y) const {
  const auto [i, j, a, b] = grid_cell(pad_, count_x_, count_y_, x, y);
  const double d00 = distance_[index_of(i, j, count_x_)];
  const double d10 = distance_[index_of(i + 1, j, count_x_)];
  const double d01 = distance_[index_of(i, j + 1, count_x_)];
  const double d11 = distance_[index_of(i + 1, j + 1, count_x_)];
  if (d00 == 0 && d10 == 0 && d01 == 0 && d11 == 0) return 0.0;
  if (!std::isfinite(d00 + d10 + d01 + d11)) return std::numeric_limits<double>::infinity();
  return (1 - a) * (1 - b) * d00 + a * (1 - b) * d10 + (1 - a) * b * d01 + a * b * d11;
}

std::vector<std::string> PadSupport::rows() const {
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(count_y_));
  for (int j = 0; j < count_y_; ++j) {
    std::string row(static_cast<std::size_t>(count_x_), '0');
    for (int i = 0; i < count_x_; ++i) {
      if (supported(i, j)) row[static_cast<std::size_t>(i)] = '1';
    }
    out.push_back(std::move(row));
  }
  return out;
}

PadSupport PadSupport::from_rows(const PadSize& pad, double resolution_mm, const std::vector<std::string>& rows,
                                 double low_mm, double high_mm, const std::string& where) {
  const PadSupport whole(pad, resolution_mm, low_mm, high_mm);
  if (rows.size() != static_cast<std::size_t>(whole.count_y())) {
    throw InvalidInput(where + ": expected " + std::to_string(whole.count_y()) + " rows (the " + num(pad.length_mm) +
                       " mm pad length at " + num(resolution_mm) + " mm), got " + std::to_string(rows.size()));
  }
  std::vector<std::uint8_t> mask;
  mask.reserve(whole.mask().size());
  for (std::size_t j = 0; j < rows.size(); ++j) {
    if (rows[j].size() != static_cast<std::size_t>(whole.count_x())) {
      throw InvalidInput(where + "[" + std::to_string(j) + "]: expected " + std::to_string(whole.count_x()) +
                         " characters, got " + std::to_string(rows[j].size()));
    }
    for (const char c : rows[j]) {
      if (c != '0' && c != '1') {
        throw InvalidInput(where + "[" + std::to_string(j) + "]: expected only '0' and '1', got '" + std::string(1, c) +
                           "'");
      }
      mask.push_back(c == '1' ? 1 : 0);
    }
  }
  return PadSupport(pad, resolution_mm, std::move(mask), low_mm, high_mm);
}

PadSupport compute_pad_support(const std::vector<std::vector<Eigen::Vector3d>>& members, const PadSize& pad,
                               const SupportOptions& options) {
  if (!(std::isfinite(options.coverage_radius_mm) && options.coverage_radius_mm > 0)) {
    throw InvalidInput("support: coverage_radius_mm expected > 0, got " + num(options.coverage_radius_mm));
  }
  if (!(std::isfinite(options.dilation_mm) && options.dilation_mm >= 0)) {
    throw InvalidInput("support: dilation_mm expected >= 0, got " + num(options.dilation_mm));
  }
  const PadSupport grid(pad, options.resolution_mm, 0, 0);
  const int nx = grid.count_x();
  const int ny = grid.count_y();
  const double dx = pad.width_mm / (nx - 1);
  const double dy = pad.length_mm / (ny - 1);
  // A disc of coverage + dilation around every point: the dilation of the covered set by a disc
  // equals covering with the summed radius.
  const double radius = options.coverage_radius_mm + options.dilation_mm;
  const double r2 = radius * radius;
  std::vector<std::uint8_t> mask(grid.mask().size(), 0);
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const auto& area : members) {
    for (const Eigen::Vector3d& p : area) {
      if (!p.allFinite()) throw InvalidInput("support: a member point is not finite");
      if (std::abs(p.x()) > 0.5 * pad.width_mm || std::abs(p.y()) > 0.5 * pad.length_mm) continue;
      low = std::min(low, p.z());
      high = std::max(high, p.z());
      const int i0 = std::max(0, static_cast<int>(std::floor((p.x() - radius + 0.5 * pad.width_mm) / dx)));
      const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((p.x() + radius + 0.5 * pad.width_mm) / dx)));
      const int j0 = std::max(0, static_cast<int>(std::floor((p.y() - radius + 0.5 * pad.length_mm) / dy)));
      const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((p.y() + radius + 0.5 * pad.length_mm) / dy)));
      for (int j = j0; j <= j1; ++j) {
        const double ey = grid.node_y(j) - p.y();
        for (int i = i0; i <= i1; ++i) {
          const double ex = grid.node_x(i) - p.x();
          if (ex * ex + ey * ey <= r2) mask[index_of(i, j, nx)] = 1;
        }
      }
    }
  }
  if (!(low <= high)) throw InvalidInput("support: no member point lies on the pad");
  return PadSupport(pad, options.resolution_mm, std::move(mask), low, high);
}

double PrintedPad::rim_at(double x, double y) const {
  if (rim_mm.empty()) return std::clamp(surface.height_at(x, y), support.low_mm(), support.high_mm());
  return bilinear(support, rim_mm, x, y);
}

double PrintedPad::height_at(double x, double y) const {
  const double s = std::clamp(surface.height_at(x, y), support.low_mm(), support.high_mm());
  const double d = support.distance_mm(x, y);
  if (d == 0.0) return s;
  if (falloff == PadFalloff::surface || rim_mm.empty()) return floor_mm + smooth_weight(d, falloff_mm) * (s - floor_mm);
  // Across the support's boundary cells (d < one grid step) B moves from S to R, so P is
  // continuous where the cells' bilinear R differs from S by S's curvature between nodes.
  const double v = smooth_weight(d, support.resolution_mm());
  const double base = std::clamp(v * s + (1 - v) * rim_at(x, y), floor_mm, support.high_mm());
  return floor_mm + smooth_weight(d, falloff_mm) * (base - floor_mm);
}

std::function<double(double, double)> PrintedPad::height_function() const {
  auto shared = std::make_shared<const PrintedPad>(*this);
  return [shared](double x, double y) { return shared->height_at(x, y); };
}

PrintedPad make_printed_pad(const BezierPatch& surface, const PadSupport& support, const PrintedPadOptions& options) {
  if (!(std::isfinite(options.falloff_mm) && options.falloff_mm > 0)) {
    throw InvalidInput("printed pad: falloff_mm expected > 0, got " + num(options.falloff_mm));
  }
  const PadSize& a = surface.pad();
  const PadSize& b = support.pad();
  if (std::abs(a.width_mm - b.width_mm) > 1e-9 || std::abs(a.length_mm - b.length_mm) > 1e-9) {
    throw InvalidInput("printed pad: the support's pad " + num(b.width_mm) + " × " + num(b.length_mm) +
                       " mm is not the surface's " + num(a.width_mm) + " × " + num(a.length_mm) + " mm");
  }
  PrintedPad pad;
  pad.surface = surface;
  pad.support = support;
  pad.falloff_mm = options.falloff_mm;
  pad.falloff = options.falloff;
  pad.floor_mm = std::numeric_limits<double>::infinity();
  std::vector<double> rim(support.mask().size(), 0.0);
  for (int j = 0; j < support.count_y(); ++j) {
    for (int i = 0; i < support.count_x(); ++i) {
      if (!support.supported(i, j)) continue;
      const double s = surface.height_at(support.node_x(i), support.node_y(j));
      const double clamped = std::clamp(s, support.low_mm(), support.high_mm());
      pad.floor_mm = std::min(pad.floor_mm, clamped);
      rim[index_of(i, j, support.count_x())] = clamped;
    }
  }
  if (!std::isfinite(pad.floor_mm)) {
    pad.floor_mm = support.low_mm();
    return pad;  // nothing supported: the pad is F everywhere, whatever the rule
  }
  if (options.falloff == PadFalloff::rim) {
    harmonic_fill(rim, support.mask(), support.count_x(), support.count_y());
    pad.rim_mm = std::move(rim);
  }
  return pad;
}

namespace {

/// Printed height, fitted height and support membership at every node of a print grid.
struct PrintGridSamples {
  int nx = 0;
  int ny = 0;
  std::vector<double> printed;   ///< mm
  std::vector<double> fitted;    ///< mm
  std::vector<std::uint8_t> on;  ///< 1 where the node is on the support
};

PrintGridSamples sample_print_grid(const std::function<double(double, double)>& printed, const BezierPatch& surface,
                                   const PadSupport& support, const PadSupport& grid) {
  PrintGridSamples g;
  g.nx = grid.count_x();
  g.ny = grid.count_y();
  g.printed.resize(grid.mask().size());
  g.fitted.resize(grid.mask().size());
  g.on.resize(grid.mask().size());
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = index_of(i, j, g.nx);
      g.printed[k] = printed(grid.node_x(i), grid.node_y(j));
      g.fitted[k] = surface.height_at(grid.node_x(i), grid.node_y(j));
      g.on[k] = support.contains(grid.node_x(i), grid.node_y(j)) ? 1 : 0;
    }
  }
  return g;
}

/// The height ranges, the support's share and the clamped share of it.
void add_height_figures(const PrintGridSamples& g, PrintedPadFigures& f) {
  f.lowest_supported_fitted_mm = std::numeric_limits<double>::infinity();
  f.highest_supported_fitted_mm = -std::numeric_limits<double>::infinity();
  f.lowest_supported_printed_mm = std::numeric_limits<double>::infinity();
  std::size_t supported = 0, clamped = 0;
  for (std::size_t k = 0; k < g.printed.size(); ++k) {
    if (!g.on[k]) continue;
    const double p = g.printed[k];
    const double s = g.fitted[k];
    ++supported;
    if (std::abs(p - s) > 1e-6) ++clamped;
    f.lowest_supported_fitted_mm = std::min(f.lowest_supported_fitted_mm, s);
    f.lowest_supported_printed_mm = std::min(f.lowest_supported_printed_mm, p);
    f.highest_supported_fitted_mm = std::max(f.highest_supported_fitted_mm, s);
    f.max_deviation_on_support_mm = std::max(f.max_deviation_on_support_mm, std::abs(p - s));
  }
  f.printed_low_mm = *std::min_element(g.printed.begin(), g.printed.end());
  f.printed_high_mm = *std::max_element(g.printed.begin(), g.printed.end());
  f.fitted_low_mm = *std::min_element(g.fitted.begin(), g.fitted.end());
  f.fitted_high_mm = *std::max_element(g.fitted.begin(), g.fitted.end());
  f.support_fraction = static_cast<double>(supported) / static_cast<double>(g.printed.size());
  f.clamped_on_support_fraction = supported > 0 ? static_cast<double>(clamped) / static_cast<double>(supported) : 0;
}

/// Plateau, recess, raised and near-flat unsupported shares of the grid: `low` is the level below
/// which printing adds nothing no member asked for, `gentle` the height step (mm) between
/// neighbours that counts as near flat.
void add_area_figures(const PrintGridSamples& g, double low, double gentle, PrintedPadFigures& f) {
  const int nx = g.nx;
  const int ny = g.ny;
  std::size_t plateau = 0, recess = 0, raised = 0, near_flat = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = index_of(i, j, nx);
      const double v = g.printed[k];
      const auto within = [&](int ii, int jj, double tolerance) {
        return ii < 0 || jj < 0 || ii >= nx || jj >= ny || std::abs(g.printed[index_of(ii, jj, nx)] - v) <= tolerance;
      };
      const auto level_within = [&](double tolerance) {
        return within(i - 1, j, tolerance) && within(i + 1, j, tolerance) && within(i, j - 1, tolerance) &&
               within(i, j + 1, tolerance);
      };
      // 0.01 mm: the lowest supported point on this grid and on the support's own grid differ by the
      // surface's curvature between nodes (up to 2 µm measured on the bundled example).
      if (!g.on[k] && v <= low + 0.01) {
        ++recess;
        continue;
      }
      if (v > low + 0.01 && std::abs(v - g.fitted[k]) > 1e-6 && level_within(1e-9)) ++plateau;
      if (!g.on[k] && v > low + 0.01) {
        ++raised;
        if (level_within(gentle)) ++near_flat;
      }
    }
  }
  const auto n = static_cast<double>(g.printed.size());
  f.plateau_fraction = static_cast<double>(plateau) / n;
  f.recess_fraction = static_cast<double>(recess) / n;
  f.raised_unsupported_fraction = static_cast<double>(raised) / n;
  f.near_flat_unsupported_fraction = static_cast<double>(near_flat) / n;
}

}  // namespace

PrintedPadFigures printed_pad_figures(const std::function<double(double, double)>& printed, const BezierPatch& surface,
                                      const PadSupport& support, double resolution_mm) {
  const PadSupport grid(support.pad(), resolution_mm, 0, 0);
  const PrintGridSamples samples = sample_print_grid(printed, surface, support, grid);
  PrintedPadFigures f;
  add_height_figures(samples, f);
  // The level below which printing adds nothing no member asked for: the deepest supported point.
  const double low = f.support_fraction > 0 ? f.lowest_supported_printed_mm : support.low_mm();
  const double gentle =
      0.05 * std::min(support.pad().width_mm / (samples.nx - 1), support.pad().length_mm / (samples.ny - 1));
  add_area_figures(samples, low, gentle, f);
  return f;
}

}  // namespace tipforge
