#include "tipforge/fit/bezier_patch.hpp"

#include "tipforge/core/errors.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace tipforge {
namespace {

void check_pad(const PadSize& pad) {
  if (!std::isfinite(pad.width_mm) || !std::isfinite(pad.length_mm) || pad.width_mm <= 0 || pad.length_mm <= 0) {
    std::ostringstream message;
    message << "fit: pad size (width_mm = " << pad.width_mm << ", length_mm = " << pad.length_mm
            << ") must be finite and positive";
    throw InvalidInput(message.str());
  }
}

double clamp01(double t) {
  return std::min(1.0, std::max(0.0, t));
}

/// Binomial coefficient for small n.
double binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

}  // namespace

CubicBernstein::CubicBernstein(double t) {
  const double s = 1 - t;
  value = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  derivative = {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
}

BezierPatch::BezierPatch(const PadSize& pad) : pad_(pad) {
  check_pad(pad);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d xy = grid_xy(pad, i, j);
      control_[i * 4 + j] = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    }
  }
}

BezierPatch::BezierPatch(const PadSize& pad, const ControlPoints& control_points)
    : pad_(pad), control_(control_points) {
  check_pad(pad);
  const double tolerance = 1e-12;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d& p = control_[i * 4 + j];
      if (!p.allFinite()) {
        std::ostringstream message;
        message << "fit: Bézier control point rho_" << i << j << " = (" << p.x() << ", " << p.y() << ", " << p.z()
                << ") must have finite coordinates";
        throw InvalidInput(message.str());
      }
      const Eigen::Vector2d xy = grid_xy(pad, i, j);
      if (std::abs(p.x() - xy.x()) > tolerance || std::abs(p.y() - xy.y()) > tolerance) uniform_xy_ = false;
    }
  }
}

BezierPatch BezierPatch::from_heights(const PadSize& pad, const Eigen::Matrix4d& heights) {
  check_pad(pad);
  ControlPoints control;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d xy = grid_xy(pad, i, j);
      control[i * 4 + j] = Eigen::Vector3d(xy.x(), xy.y(), heights(i, j));
    }
  }
  return BezierPatch(pad, control);
}

Eigen::Vector2d BezierPatch::grid_xy(const PadSize& pad, int i, int j) {
  const auto coordinate = [](double extent, int k) {
    if (k == 0) return -extent / 2;
    if (k == 3) return extent / 2;
    return -extent / 2 + k * extent / 3;
  };
  return {coordinate(pad.width_mm, i), coordinate(pad.length_mm, j)};
}

Eigen::Matrix4d BezierPatch::heights() const {
  Eigen::Matrix4d z;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) z(i, j) = control_[i * 4 + j].z();
  return z;
}

Eigen::Vector3d BezierPatch::position(double u, double v) const {
  const CubicBernstein bu(u);
  const CubicBernstein bv(v);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d row = Eigen::Vector3d::Zero();
    for (int j = 0; j < 4; ++j) row += bv.value[j] * control_[i * 4 + j];
    p += bu.value[i] * row;
  }
  return p;
}

PatchPoint BezierPatch::evaluate(double u, double v) const {
  const CubicBernstein bu(u);
  const CubicBernstein bv(v);
  PatchPoint out;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d row = Eigen::Vector3d::Zero();
    Eigen::Vector3d row_dv = Eigen::Vector3d::Zero();
    for (int j = 0; j < 4; ++j) {
      row += bv.value[j] * control_[i * 4 + j];
      row_dv += bv.derivative[j] * control_[i * 4 + j];
    }
    out.position += bu.value[i] * row;
    out.du += bu.derivative[i] * row;
    out.dv += bu.value[i] * row_dv;
  }
  return out;
}

double BezierPatch::xy_jacobian(double u, double v) const {
  const PatchPoint p = evaluate(u, v);
  return p.du.x() * p.dv.y() - p.dv.x() * p.du.y();
}

std::array<double, 36> BezierPatch::jacobian_bernstein_coefficients() const {
  // det = x_u y_v − x_v y_u with x_u = 3 Σ B²_i(u) B³_j(v) (x_{i+1,j} − x_ij) etc.; products of
  // Bernstein polynomials B^a_i B^b_k = C(a,i) C(b,k) / C(a+b,i+k) B^{a+b}_{i+k}.
  std::array<double, 36> d{};
  const auto x = [this](int i, int j) { return control_[i * 4 + j].x(); };
  const auto y = [this](int i, int j) { return control_[i * 4 + j].y(); };
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) {
        for (int l = 0; l < 3; ++l) {
          const int p = i + k;
          const int q = j + l;
          // term x_u · y_v: u-degrees (2, 3), v-degrees (3, 2)
          const double cu1 = binomial(2, i) * binomial(3, k) / binomial(5, p);
          const double cv1 = binomial(3, j) * binomial(2, l) / binomial(5, q);
          const double xu = x(i + 1, j) - x(i, j);
          const double yv = y(k, l + 1) - y(k, l);
          d[p * 6 + q] += 9 * cu1 * cv1 * xu * yv;
        }
      }
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < 4; ++l) {
          const int p = i + k;
          const int q = j + l;
          // term x_v · y_u: u-degrees (3, 2), v-degrees (2, 3)
          const double cu2 = binomial(3, i) * binomial(2, k) / binomial(5, p);
          const double cv2 = binomial(2, j) * binomial(3, l) / binomial(5, q);
          const double xv = x(i, j + 1) - x(i, j);
          const double yu = y(k + 1, l) - y(k, l);
          d[p * 6 + q] -= 9 * cu2 * cv2 * xv * yu;
        }
      }
    }
  }
  return d;
}

Eigen::Vector2d BezierPatch::parameters_at(double x, double y) const {
  const double w = pad_.width_mm;
  const double l = pad_.length_mm;
  Eigen::Vector2d uv(clamp01((x + w / 2) / w), clamp01((y + l / 2) / l));
  if (uniform_xy_) return uv;

  // Projected Newton (Gauss–Newton on the free coordinates when a bound is active) on
  // F(u, v) = xy(u, v) − (x, y), with backtracking on |F|².
  const Eigen::Vector2d target(x, y);
  const double tolerance = 1e-13 * (w + l);
  const auto residual = [&](const Eigen::Vector2d& t) {
    return Eigen::Vector2d(position(t.x(), t.y()).head<2>() - target);
  };
  Eigen::Vector2d f = residual(uv);
  for (int iteration = 0; iteration < 100 && f.norm() > tolerance; ++iteration) {
    const PatchPoint p = evaluate(uv.x(), uv.y());
    Eigen::Matrix2d jacobian;
    jacobian.col(0) = p.du.head<2>();
    jacobian.col(1) = p.dv.head<2>();
    Eigen::Vector2d step;
    const double det = jacobian.determinant();
    if (std::abs(det) > 1e-12 * w * l) {
      step = -jacobian.inverse() * f;
    } else {
      step = -jacobian.transpose() * f / std::max(jacobian.squaredNorm(), 1e-300);
    }
    bool fixed[2] = {false, false};
    for (int k = 0; k < 2; ++k) {
      fixed[k] = (uv[k] <= 0 && step[k] < 0) || (uv[k] >= 1 && step[k] > 0);
    }
    if (fixed[0] || fixed[1]) {
      step.setZero();
      for (int k = 0; k < 2; ++k) {
        if (fixed[k]) continue;
        const Eigen::Vector2d column = jacobian.col(k);
        const double norm2 = column.squaredNorm();
        if (norm2 > 0) step[k] = -column.dot(f) / norm2;
      }
    }
    double t = 1;
    bool accepted = false;
    Eigen::Vector2d candidate = uv;
    Eigen::Vector2d f_candidate = f;
    for (int halving = 0; halving < 40; ++halving, t /= 2) {
      candidate = (uv + t * step).unaryExpr([](double c) { return clamp01(c); });
      f_candidate = residual(candidate);
      if (f_candidate.squaredNorm() < f.squaredNorm()) {
        accepted = true;
        break;
      }
    }
    if (!accepted || (candidate - uv).norm() < 1e-15) break;
    uv = candidate;
    f = f_candidate;
  }
  return uv;
}

double BezierPatch::height_at(double x, double y) const {
  const Eigen::Vector2d uv = parameters_at(x, y);
  return position(uv.x(), uv.y()).z();
}

Eigen::Matrix<double, 16, 16> thin_plate_energy_matrix(const PadSize& pad) {
  check_pad(pad);
  const double w = pad.width_mm;
  const double l = pad.length_mm;
  // 4-point Gauss–Legendre on [0, 1]: exact up to degree 7 (the integrands have degree ≤ 6).
  const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double wa = (18.0 + std::sqrt(30.0)) / 36.0;
  const double wb = (18.0 - std::sqrt(30.0)) / 36.0;
  const std::array<double, 4> nodes = {(1 - b) / 2, (1 - a) / 2, (1 + a) / 2, (1 + b) / 2};
  const std::array<double, 4> weights = {wb / 2, wa / 2, wa / 2, wb / 2};
  const auto second = [](double t) { return std::array<double, 4>{6 * (1 - t), 18 * t - 12, 6 - 18 * t, 6 * t}; };
  Eigen::Matrix<double, 16, 16> k = Eigen::Matrix<double, 16, 16>::Zero();
  for (int p = 0; p < 4; ++p) {
    const CubicBernstein bu(nodes[p]);
    const std::array<double, 4> bu2 = second(nodes[p]);
    for (int q = 0; q < 4; ++q) {
      const CubicBernstein bv(nodes[q]);
      const std::array<double, 4> bv2 = second(nodes[q]);
      Eigen::Matrix<double, 16, 1> s_xx;
      Eigen::Matrix<double, 16, 1> s_xy;
      Eigen::Matrix<double, 16, 1> s_yy;
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          s_xx[i * 4 + j] = bu2[i] * bv.value[j] / (w * w);
          s_xy[i * 4 + j] = bu.derivative[i] * bv.derivative[j] / (w * l);
          s_yy[i * 4 + j] = bu.value[i] * bv2[j] / (l * l);
        }
      }
      // dx dy = w·l du dv.
      const double weight = weights[p] * weights[q] * w * l;
      k.noalias() += weight * (s_xx * s_xx.transpose() + 2 * s_xy * s_xy.transpose() + s_yy * s_yy.transpose());
    }
  }
  return (k + k.transpose()) / 2;
}

double thin_plate_energy(const BezierPatch& patch) {
  const Eigen::Matrix<double, 16, 16> k = thin_plate_energy_matrix(patch.pad());
  Eigen::Matrix<double, 16, 1> z;
  for (int c = 0; c < 16; ++c) z[c] = patch.control_points()[static_cast<std::size_t>(c)].z();
  return z.dot(k * z);
}

SurfaceSamples discretise_surface(const BezierPatch& patch, double resolution_mm) {
  const PadSize& pad = patch.pad();
  if (!std::isfinite(resolution_mm) || resolution_mm <= 0) {
    std::ostringstream message;
    message << "fit: resolution_mm = " << resolution_mm << " must be finite and positive";
    throw InvalidInput(message.str());
  }
  const double nu_real = std::ceil(pad.width_mm / resolution_mm - 1e-9);
  const double nv_real = std::ceil(pad.length_mm / resolution_mm - 1e-9);
  if ((nu_real + 1) * (nv_real + 1) > 4e6) {
    std::ostringstream message;
    message << "fit: resolution_mm = " << resolution_mm << " over a " << pad.width_mm << " x " << pad.length_mm
            << " mm pad would give more than 4e6 surface samples; expected a coarser resolution";
    throw InvalidInput(message.str());
  }
  const int nu = std::max(1, static_cast<int>(nu_real));
  const int nv = std::max(1, static_cast<int>(nv_real));
  SurfaceSamples samples;
  samples.count_u = nu + 1;
  samples.count_v = nv + 1;
  const std::size_t count = static_cast<std::size_t>(nu + 1) * static_cast<std::size_t>(nv + 1);
  samples.points.reserve(count);
  samples.parameters.reserve(count);
  // Bernstein values per column and row, then a tensor product per sample.
  std::vector<CubicBernstein> bu;
  std::vector<CubicBernstein> bv;
  for (int k = 0; k <= nu; ++k) bu.emplace_back(static_cast<double>(k) / nu);
  for (int m = 0; m <= nv; ++m) bv.emplace_back(static_cast<double>(m) / nv);
  const BezierPatch::ControlPoints& control = patch.control_points();
  for (int m = 0; m <= nv; ++m) {
    std::array<Eigen::Vector3d, 4> rows;  // Σ_j B_j(v) ρ_ij for each i
    for (int i = 0; i < 4; ++i) {
      rows[i].setZero();
      for (int j = 0; j < 4; ++j) rows[i] += bv[m].value[j] * control[i * 4 + j];
    }
    for (int k = 0; k <= nu; ++k) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) p += bu[k].value[i] * rows[i];
      samples.points.push_back(p);
      samples.parameters.emplace_back(static_cast<double>(k) / nu, static_cast<double>(m) / nv);
    }
  }
  return samples;
}

}  // namespace tipforge
