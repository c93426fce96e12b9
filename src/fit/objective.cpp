// Eq. 10's objective: γ matching of a primitive against τ(ρ), the smooth inner model with fixed
// matches and its analytic gradient, the least-squares start and the flat-tip baseline.

#include "fit_internal.hpp"

#include "tipforge/core/errors.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace tipforge {
namespace fit_detail {
namespace {

void require(bool ok, const std::string& field, const std::string& expected, double value) {
  if (ok) return;
  std::ostringstream message;
  message << "fit: FitOptions::" << field << " = " << value << " is out of range; expected " << expected;
  throw InvalidInput(message.str());
}

}  // namespace

void validate_options(const FitOptions& o) {
  require(o.parameterisation == SurfaceParameterisation::height_field ||
              o.parameterisation == SurfaceParameterisation::paper,
          "parameterisation", "height_field or paper", static_cast<double>(static_cast<int>(o.parameterisation)));
  require(std::isfinite(o.resolution_mm) && o.resolution_mm > 0, "resolution_mm", "a finite value > 0 mm",
          o.resolution_mm);
  require(std::isfinite(o.inner_relative_tolerance) && o.inner_relative_tolerance >= 0, "inner_relative_tolerance",
          "a finite value >= 0", o.inner_relative_tolerance);
  require(o.max_inner_evaluations >= 1, "max_inner_evaluations", "at least 1", o.max_inner_evaluations);
  require(o.max_outer_rounds >= 0, "max_outer_rounds", "at least 0", o.max_outer_rounds);
  require(std::isfinite(o.outer_relative_tolerance) && o.outer_relative_tolerance >= 0, "outer_relative_tolerance",
          "a finite value >= 0", o.outer_relative_tolerance);
  require(std::isfinite(o.smoothness_weight) && o.smoothness_weight >= 0, "smoothness_weight", "a finite value >= 0",
          o.smoothness_weight);
  require(std::isfinite(o.start_regularisation) && o.start_regularisation >= 0, "start_regularisation",
          "a finite value >= 0", o.start_regularisation);
  require(o.min_member_points >= 1, "min_member_points", "at least 1", o.min_member_points);
  require(std::isfinite(o.monotone_margin_mm) && o.monotone_margin_mm > 0, "monotone_margin_mm",
          "a finite value > 0 mm", o.monotone_margin_mm);
  require(std::isfinite(o.paper_step_mm) && o.paper_step_mm > 0, "paper_step_mm", "a finite value > 0 mm",
          o.paper_step_mm);
  require(std::isfinite(o.jacobian_margin_fraction) && o.jacobian_margin_fraction > 0 && o.jacobian_margin_fraction < 1,
          "jacobian_margin_fraction", "a value in (0, 1)", o.jacobian_margin_fraction);
}

void validate_finite_members(const std::vector<AreaPoints>& members) {
  if (members.empty()) {
    throw InvalidInput("fit: the contact primitive has no member contact area; expected at least one");
  }
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (members[i].empty()) {
      std::ostringstream message;
      message << "fit: member contact area " << i << " of the primitive has no point; expected at least one";
      throw InvalidInput(message.str());
    }
    for (std::size_t k = 0; k < members[i].size(); ++k) {
      if (!members[i][k].allFinite()) {
        std::ostringstream message;
        message << "fit: member contact area " << i << ", point " << k
                << " has a non-finite coordinate; expected finite x, y, z in mm";
        throw InvalidInput(message.str());
      }
    }
  }
}

void validate_members(const std::vector<AreaPoints>& members, const PadSize& pad, const FitOptions& options) {
  validate_options(options);
  const BezierPatch pad_check(pad);  // throws for a bad pad size
  (void)pad_check;
  validate_finite_members(members);
  std::size_t total = 0;
  const double tolerance = 1e-6;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (members[i].size() < static_cast<std::size_t>(options.min_member_points)) {
      std::ostringstream message;
      message << "fit: member contact area " << i << " of the primitive has " << members[i].size()
              << " points; expected at least FitOptions::min_member_points = " << options.min_member_points;
      throw InvalidInput(message.str());
    }
    for (std::size_t k = 0; k < members[i].size(); ++k) {
      const Eigen::Vector3d& p = members[i][k];
      if (std::abs(p.x()) > pad.width_mm / 2 + tolerance || std::abs(p.y()) > pad.length_mm / 2 + tolerance) {
        std::ostringstream message;
        message << "fit: member contact area " << i << ", point " << k << " at (x, y) = (" << p.x() << ", " << p.y()
                << ") mm lies outside the pad; expected x in [" << -pad.width_mm / 2 << ", " << pad.width_mm / 2
                << "] and y in [" << -pad.length_mm / 2 << ", " << pad.length_mm / 2 << "] (fingertip frame F)";
        throw InvalidInput(message.str());
      }
    }
    total += members[i].size();
  }
  if (total < 16) {
    std::ostringstream message;
    message << "fit: the contact primitive's members hold " << total
            << " points together; expected at least 16 to determine the 16 control heights of the bicubic surface";
    throw InvalidInput(message.str());
  }
}

PrimitiveMatcher::PrimitiveMatcher(const std::vector<AreaPoints>& members, const PadSize& pad, double resolution_mm,
                                   const PadSupport* support)
    : members_(&members), support_(support), resolution_mm_(resolution_mm) {
  sample_count_ = samples(BezierPatch(pad)).points.size();
  member_trees_.resize(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    // γ(τ, C): τ is the first argument, so it is "the smaller set" also when the sizes are equal.
    if (members[i].size() >= sample_count_) member_trees_[i] = std::make_unique<KdTree>(members[i]);
  }
}

SurfaceSamples PrimitiveMatcher::samples(const BezierPatch& surface) const {
  SurfaceSamples tau = discretise_surface(surface, resolution_mm_);
  if (support_ == nullptr) return tau;
  SurfaceSamples kept;
  kept.count_u = tau.count_u;
  kept.count_v = tau.count_v;
  for (std::size_t k = 0; k < tau.points.size(); ++k) {
    if (!support_->contains(tau.points[k].x(), tau.points[k].y())) continue;
    kept.points.push_back(tau.points[k]);
    kept.parameters.push_back(tau.parameters[k]);
  }
  // A support always holds the nodes around its members' points; keep τ whole if it does not.
  return kept.points.empty() ? tau : kept;
}

PrimitiveMatches PrimitiveMatcher::match(const BezierPatch& surface) const {
  const SurfaceSamples tau = samples(surface);
  const std::vector<AreaPoints>& members = *members_;
  PrimitiveMatches out;
  out.sample_parameters = tau.parameters;
  out.member_objectives.assign(members.size(), 0.0);
  const bool need_tau_tree =
      std::any_of(member_trees_.begin(), member_trees_.end(), [](const auto& tree) { return tree == nullptr; });
  std::unique_ptr<KdTree> tau_tree;
  if (need_tau_tree) tau_tree = std::make_unique<KdTree>(tau.points);
  std::size_t pair_count = 0;
  for (std::size_t i = 0; i < members.size(); ++i) {
    pair_count += member_trees_[i] ? tau.points.size() : members[i].size();
  }
  out.pairs.reserve(pair_count);
  for (std::size_t i = 0; i < members.size(); ++i) {
    const AreaPoints& area = members[i];
    double sum = 0;
    if (!member_trees_[i]) {
      const double weight = 1.0 / static_cast<double>(area.size());
      for (const Eigen::Vector3d& p : area) {
        const std::size_t g = tau_tree->nearest(p).index;
        const double dz = p.z() - tau.points[g].z();
        sum += dz * dz;
        out.pairs.push_back(MatchedPair{g, i, p, weight});
      }
      out.member_objectives[i] = sum * weight;
    } else {
      const double weight = 1.0 / static_cast<double>(tau.points.size());
      for (std::size_t g = 0; g < tau.points.size(); ++g) {
        const Eigen::Vector3d& q = area[member_trees_[i]->nearest(tau.points[g]).index];
        const double dz = tau.points[g].z() - q.z();
        sum += dz * dz;
        out.pairs.push_back(MatchedPair{g, i, q, weight});
      }
      out.member_objectives[i] = sum * weight;
    }
    out.objective += out.member_objectives[i];
  }
  std::stable_sort(out.pairs.begin(), out.pairs.end(),
                   [](const MatchedPair& a, const MatchedPair& b) { return a.sample < b.sample; });
  return out;
}

SmoothnessTerm::SmoothnessTerm(const PadSize& pad, double lambda)
    : k_(thin_plate_energy_matrix(pad)), lambda_(lambda) {}

double SmoothnessTerm::evaluate(const BezierPatch::ControlPoints& control, SurfaceParameterisation parameterisation,
                                Eigen::VectorXd* gradient) const {
  Eigen::Matrix<double, 16, 1> z;
  for (int c = 0; c < 16; ++c) z[c] = control[static_cast<std::size_t>(c)].z();
  const Eigen::Matrix<double, 16, 1> kz = k_ * z;
  if (gradient) {
    if (parameterisation == SurfaceParameterisation::paper) {
      gradient->setZero(48);
      for (Eigen::Index c = 0; c < 16; ++c) (*gradient)[3 * c + 2] = 2 * lambda_ * kz[c];
    } else {
      *gradient = 2 * lambda_ * kz;
    }
  }
  return lambda_ * z.dot(kz);
}

MatchedModel::MatchedModel(const PrimitiveMatches& matches) {
  // Renumber the samples that occur in a pair; pairs are usually sorted by sample already.
  std::vector<int> renumber(matches.sample_parameters.size(), -1);
  std::vector<std::size_t> used;
  pair_sample_.reserve(matches.pairs.size());
  for (const MatchedPair& pair : matches.pairs) {
    int& id = renumber.at(pair.sample);
    if (id < 0) {
      id = static_cast<int>(used.size());
      used.push_back(pair.sample);
    }
    pair_sample_.push_back(id);
  }
  weights_.resize(used.size());
  for (std::size_t s = 0; s < used.size(); ++s) {
    const Eigen::Vector2d& uv = matches.sample_parameters[used[s]];
    const CubicBernstein bu(uv.x());
    const CubicBernstein bv(uv.y());
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        weights_[s](0, i * 4 + j) = bu.value[i] * bv.value[j];
        weights_[s](1, i * 4 + j) = bu.derivative[i] * bv.value[j];
        weights_[s](2, i * 4 + j) = bu.value[i] * bv.derivative[j];
      }
    }
  }
  data_.resize(3, static_cast<Eigen::Index>(matches.pairs.size()));
  weight_.reserve(matches.pairs.size());
  for (std::size_t k = 0; k < matches.pairs.size(); ++k) {
    data_.col(static_cast<Eigen::Index>(k)) = matches.pairs[k].data_point;
    weight_.push_back(matches.pairs[k].weight);
  }
}

double MatchedModel::evaluate(const BezierPatch::ControlPoints& control, SurfaceParameterisation parameterisation,
                              Eigen::VectorXd* gradient) const {
  Eigen::Matrix<double, 16, 3> p;
  for (int k = 0; k < 16; ++k) p.row(k) = control[static_cast<std::size_t>(k)].transpose();
  Eigen::Matrix<double, 16, 3> g_p = Eigen::Matrix<double, 16, 3>::Zero();
  double value = 0;
  std::size_t k = 0;
  const std::size_t pair_count = pair_sample_.size();
  while (k < pair_count) {
    // One run of pairs on the same sample: rows ω, ω_u, ω_v of the sample.
    const std::size_t s = pair_sample_[k];
    const Eigen::Matrix3d frame = weights_[s].lazyProduct(p);
    const Eigen::Vector3d omega = frame.row(0).transpose();
    const Eigen::Vector3d a = frame.row(1).transpose();
    const Eigen::Vector3d b = frame.row(2).transpose();
    const Eigen::Vector3d n = a.cross(b);
    const double m = n.squaredNorm();
    const double q = n.z();
    Eigen::Matrix3d g_frame = Eigen::Matrix3d::Zero();  // ∂/∂ω, ∂/∂ω_u, ∂/∂ω_v as rows
    for (; k < pair_count && pair_sample_[k] == s; ++k) {
      const Eigen::Vector3d d = data_.col(static_cast<Eigen::Index>(k)) - omega;
      const double weight = weight_[k];
      if (!(m > 1e-300)) {
        // Degenerate sample (a collapsed patch, only at infeasible trial points): plain z difference.
        value += weight * d.z() * d.z();
        g_frame(0, 2) += -2 * weight * d.z();
        continue;
      }
      const double dn = d.dot(n);
      const double e = dn * q / m;
      value += weight * e * e;
      if (!gradient) continue;
      const double factor = 2 * weight * e;
      // ∂e/∂ω = −N q/m; ∂e/∂N = (q/m) d + (dn/m) e_z − (2 dn q/m²) N; N = ω_u × ω_v.
      Eigen::Vector3d g_n = (q / m) * d - (2 * dn * q / (m * m)) * n;
      g_n.z() += dn / m;
      g_frame.row(0) -= (factor * q / m) * n.transpose();
      g_frame.row(1) += factor * b.cross(g_n).transpose();
      g_frame.row(2) += factor * g_n.cross(a).transpose();
    }
    if (gradient) g_p.noalias() += weights_[s].transpose().lazyProduct(g_frame);
  }
  if (gradient) {
    if (parameterisation == SurfaceParameterisation::paper) {
      gradient->resize(48);
      for (Eigen::Index c = 0; c < 16; ++c) gradient->segment<3>(3 * c) = g_p.row(c).transpose();
    } else {
      *gradient = g_p.col(2);
    }
  }
  return value;
}

}  // namespace fit_detail

const char* to_string(SurfaceParameterisation parameterisation) {
  switch (parameterisation) {
    case SurfaceParameterisation::height_field:
      return "height_field";
    case SurfaceParameterisation::paper:
      return "paper";
  }
  return "unknown";
}

PrimitiveMatches match_primitive(const BezierPatch& surface, const std::vector<AreaPoints>& members,
                                 double resolution_mm) {
  fit_detail::validate_finite_members(members);
  const fit_detail::PrimitiveMatcher matcher(members, surface.pad(), resolution_mm);
  return matcher.match(surface);
}

double surface_difference(const BezierPatch& surface, const AreaPoints& area, double resolution_mm) {
  return match_primitive(surface, std::vector<AreaPoints>{area}, resolution_mm).objective;
}

double primitive_objective(const BezierPatch& surface, const std::vector<AreaPoints>& members, double resolution_mm) {
  return match_primitive(surface, members, resolution_mm).objective;
}

int free_coordinate_count(SurfaceParameterisation parameterisation) {
  return parameterisation == SurfaceParameterisation::paper ? 48 : 16;
}

Eigen::VectorXd free_coordinates(const BezierPatch& surface, SurfaceParameterisation parameterisation) {
  Eigen::VectorXd x(free_coordinate_count(parameterisation));
  const BezierPatch::ControlPoints& control = surface.control_points();
  for (std::size_t k = 0; k < 16; ++k) {
    const auto index = static_cast<Eigen::Index>(k);
    if (parameterisation == SurfaceParameterisation::paper) {
      x.segment<3>(3 * index) = control[k];
    } else {
      x[index] = control[k].z();
    }
  }
  return x;
}

BezierPatch with_free_coordinates(const BezierPatch& base, SurfaceParameterisation parameterisation,
                                  const Eigen::VectorXd& coordinates) {
  if (coordinates.size() != free_coordinate_count(parameterisation)) {
    std::ostringstream message;
    message << "fit: " << coordinates.size() << " free coordinates given for the " << to_string(parameterisation)
            << " parameterisation; expected " << free_coordinate_count(parameterisation);
    throw InvalidInput(message.str());
  }
  BezierPatch::ControlPoints control = base.control_points();
  for (std::size_t k = 0; k < 16; ++k) {
    const auto index = static_cast<Eigen::Index>(k);
    if (parameterisation == SurfaceParameterisation::paper) {
      control[k] = coordinates.segment<3>(3 * index);
    } else {
      control[k].z() = coordinates[index];
    }
  }
  return BezierPatch(base.pad(), control);
}

double smoothness_lambda(const PadSize& pad, std::size_t member_count, double smoothness_weight) {
  if (!std::isfinite(smoothness_weight) || smoothness_weight < 0) {
    std::ostringstream message;
    message << "fit: FitOptions::smoothness_weight = " << smoothness_weight
            << " is out of range; expected a finite value >= 0";
    throw InvalidInput(message.str());
  }
  const BezierPatch pad_check(pad);  // throws for a bad pad size
  (void)pad_check;
  return smoothness_weight * static_cast<double>(member_count) * pad.width_mm * pad.length_mm;
}

double smoothness_energy(const BezierPatch& surface, SurfaceParameterisation parameterisation,
                         Eigen::VectorXd* gradient) {
  const fit_detail::SmoothnessTerm term(surface.pad(), 1.0);
  return term.evaluate(surface.control_points(), parameterisation, gradient);
}

double matched_objective(const BezierPatch& surface, const PrimitiveMatches& matches,
                         SurfaceParameterisation parameterisation, Eigen::VectorXd* gradient) {
  const fit_detail::MatchedModel model(matches);
  return model.evaluate(surface.control_points(), parameterisation, gradient);
}

BezierPatch least_squares_height_field(const std::vector<AreaPoints>& members, const PadSize& pad,
                                       const FitOptions& options) {
  fit_detail::validate_members(members, pad, options);
  const double w = pad.width_mm;
  const double l = pad.length_mm;
  Eigen::Matrix<double, 16, 16> normal = Eigen::Matrix<double, 16, 16>::Zero();
  Eigen::Matrix<double, 16, 1> rhs = Eigen::Matrix<double, 16, 1>::Zero();
  for (const AreaPoints& area : members) {
    // Each member weighs as one mean, like its γ term in eq. 10.
    const double weight = 1.0 / static_cast<double>(area.size());
    Eigen::Matrix<double, 16, 16> area_normal = Eigen::Matrix<double, 16, 16>::Zero();
    Eigen::Matrix<double, 16, 1> area_rhs = Eigen::Matrix<double, 16, 1>::Zero();
    for (const Eigen::Vector3d& p : area) {
      const CubicBernstein bu(std::min(1.0, std::max(0.0, (p.x() + w / 2) / w)));
      const CubicBernstein bv(std::min(1.0, std::max(0.0, (p.y() + l / 2) / l)));
      Eigen::Matrix<double, 16, 1> phi;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) phi[i * 4 + j] = bu.value[i] * bv.value[j];
      area_normal.selfadjointView<Eigen::Lower>().rankUpdate(phi);
      area_rhs += p.z() * phi;
    }
    normal += weight * Eigen::Matrix<double, 16, 16>(area_normal.selfadjointView<Eigen::Lower>());
    rhs += weight * area_rhs;
  }
  // Smoothness: the thin-plate energy λ·E of the fit, plus a tiny multiple of E that keeps the
  // system regular with smoothness_weight = 0 (E's null space, the planes, is fixed by the data).
  const auto index = [](int i, int j) { return i * 4 + j; };
  const Eigen::Matrix<double, 16, 16> smooth = thin_plate_energy_matrix(pad);
  const double lambda = smoothness_lambda(pad, members.size(), options.smoothness_weight) +
                        options.start_regularisation * normal.trace() / smooth.trace();
  Eigen::Matrix<double, 16, 16> system = normal + lambda * smooth;
  Eigen::LDLT<Eigen::Matrix<double, 16, 16>> solver(system);
  Eigen::Matrix<double, 16, 1> z = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !z.allFinite() || !solver.isPositive() ||
      solver.vectorD().minCoeff() <= 1e-14 * system.trace()) {
    // Degenerate coverage (e.g. collinear points): a small ridge makes the system regular.
    system += (1e-10 * normal.trace() / 16 + 1e-300) * Eigen::Matrix<double, 16, 16>::Identity();
    solver.compute(system);
    z = solver.solve(rhs);
  }
  if (!z.allFinite()) {
    throw SolverError("fit: the least-squares start of the surface fit has no finite solution");
  }
  Eigen::Matrix4d heights;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) heights(i, j) = z[index(i, j)];
  return BezierPatch::from_heights(pad, heights);
}

FlatTipEvaluation evaluate_flat_tip(const std::vector<AreaPoints>& members, const PadSize& pad,
                                    const FitOptions& options) {
  fit_detail::validate_members(members, pad, options);
  const PrimitiveMatches matches = match_primitive(BezierPatch(pad), members, options.resolution_mm);
  FlatTipEvaluation out;
  out.objective = matches.objective;
  out.member_objectives = matches.member_objectives;
  for (const AreaPoints& area : members) out.residuals.push_back(flat_residuals(area));
  return out;
}

}  // namespace tipforge
