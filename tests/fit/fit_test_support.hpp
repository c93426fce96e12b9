#pragma once
// Synthetic contact areas for the fit tests: points sampled from known surfaces, seeded.

#include "tipforge/fit/bezier_patch.hpp"
#include "tipforge/fit/surface_fit.hpp"

#include <cmath>
#include <cstdint>
#include <random>

namespace tipforge::fit_testing {

inline const PadSize test_pad{15.0, 20.0};

/// A concave cradle with about 1.5 mm of relief.
inline Eigen::Matrix4d cradle_heights() {
  Eigen::Matrix4d z;
  z << 1.0, 0.4, 0.3, 0.9,   //
      0.5, -0.2, -0.3, 0.4,  //
      0.6, -0.1, -0.4, 0.5,  //
      1.1, 0.5, 0.2, 0.8;
  return z;
}

/// The cradle with interior control points moved in x and y (monotone rows, corners and edges on
/// the pad): a surface of the paper parameterisation that no uniform-grid height field reproduces.
inline BezierPatch warped_cradle() {
  BezierPatch::ControlPoints control = BezierPatch::from_heights(test_pad, cradle_heights()).control_points();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.8, 0.8);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i != 0 && i != 3) control[i * 4 + j].x() += jitter(rng);
      if (j != 0 && j != 3) control[i * 4 + j].y() += jitter(rng);
    }
  }
  return BezierPatch(test_pad, control);
}

/// `n` points of `truth` at uniformly random (u, v), with Gaussian z noise of `sigma` mm.
inline AreaPoints sample_patch(const BezierPatch& truth, int n, std::uint64_t seed, double sigma = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  AreaPoints area;
  area.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double u = unit(rng);
    const double v = unit(rng);
    Eigen::Vector3d p = truth.position(u, v);
    if (sigma > 0) p.z() += noise(rng);
    area.push_back(p);
  }
  return area;
}

/// A box-edge groove z = |x − offset|·tan(angle) + tilt·y over the pad, `n` points with noise.
inline AreaPoints sample_groove(int n, std::uint64_t seed, double angle_deg, double offset_mm, double tilt,
                                double sigma) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-test_pad.width_mm / 2, test_pad.width_mm / 2);
  std::uniform_real_distribution<double> y(-test_pad.length_mm / 2, test_pad.length_mm / 2);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  const double slope = std::tan(angle_deg * 3.14159265358979323846 / 180.0);
  AreaPoints area;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d p(x(rng), y(rng), 0.0);
    p.z() = std::abs(p.x() - offset_mm) * slope + tilt * p.y() + (sigma > 0 ? noise(rng) : 0.0);
    area.push_back(p);
  }
  return area;
}

/// Three grooves with slight variations of angle, offset and tilt (one primitive).
inline std::vector<AreaPoints> groove_primitive(int points_per_area = 1500) {
  return {sample_groove(points_per_area, 11, 20.0, 0.0, 0.0, 0.02),
          sample_groove(points_per_area, 12, 22.0, 0.4, 0.01, 0.02),
          sample_groove(points_per_area, 13, 18.0, -0.3, -0.01, 0.02)};
}

}  // namespace tipforge::fit_testing
