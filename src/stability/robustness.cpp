// Perturbed executions (paper Fig. 14): the gripper moved and turned, each finger closed again to
// its planned press, the pull test recomputed; samples in parallel, each with its own random stream.

#include "stability_internal.hpp"
#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/parallel.hpp"
#include "tipforge/core/random.hpp"
#include "tipforge/stability/stability.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tipforge {
namespace {

/// SplitMix64 (Steele et al. 2014): a portable stream, so that samples are reproducible everywhere.
class SampleStream {
 public:
  SampleStream(std::uint64_t seed, std::uint64_t sample) : state_(seed ^ (0x9E3779B97F4A7C15ULL * (sample + 1))) {}
  double uniform() { return (static_cast<double>(next() >> 11U) + 0.5) * 0x1.0p-53; }  // (0, 1)
  /// Standard normal by Box–Muller (one value per call; portable, unlike std::normal_distribution).
  double normal() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * pi * uniform()); }

 private:
  std::uint64_t next() {
    const std::uint64_t z = split_mix64(state_);
    state_ += 0x9E3779B97F4A7C15ULL;
    return z;
  }
  std::uint64_t state_;
};

/// The object-frame motion of sample `i`: the gripper turned and moved about its own origin.
RigidTransform perturbation(const RigidTransform& gripper, const RobustnessOptions& o, int i) {
  SampleStream rng(o.seed, static_cast<std::uint64_t>(i));
  const double sigma_rad = o.sigma_deg * pi / 180.0;
  const Eigen::Vector3d w(rng.normal() * sigma_rad, rng.normal() * sigma_rad, rng.normal() * sigma_rad);
  const Eigen::Vector3d t(rng.normal() * o.sigma_mm, rng.normal() * o.sigma_mm, rng.normal() * o.sigma_mm);
  RigidTransform local;
  if (w.norm() > 0) local.rotation = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  local.translation = t;
  return gripper * local * gripper.inverse();
}

/// A pad's points in the object frame at the planned pose, with their signed distances.
struct NominalPad {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> distance;
  std::vector<std::size_t> face;  // each point's nearest face: the hint of its later queries
  double press = 0;               // the smallest signed distance: the planned press (negative: into the object)
};

NominalPad nominal_pad(const StabilityObject& object, const PlacedPad& pad) {
  NominalPad n;
  n.points.reserve(pad.points.size());
  n.distance.reserve(pad.points.size());
  n.face.reserve(pad.points.size());
  std::size_t hint = StabilityObject::no_hint;  // neighbouring pad points, neighbouring faces
  for (const Eigen::Vector3d& p : pad.points) {
    n.points.push_back(pad.frame.apply(p));
    n.distance.push_back(object.signed_distance(n.points.back(), hint, &hint));
    n.face.push_back(hint);
  }
  n.press = n.distance.empty() ? 0 : *std::min_element(n.distance.begin(), n.distance.end());
  return n;
}

/// A pad moved by a sample's motion: its points (object frame) and lower bounds of their signed
/// distances, sd(p') ≥ sd(p) − |p' − p| (signed distance is 1-Lipschitz), smallest first. The
/// bounds decide which points need a query at all.
struct MovedPad {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> bound;
  std::vector<std::size_t> order;
  const std::vector<std::size_t>* face = nullptr;  // the nominal nearest faces, hints
};

MovedPad moved_pad(const NominalPad& nominal, const RigidTransform& motion) {
  MovedPad m;
  m.face = &nominal.face;
  m.points.reserve(nominal.points.size());
  m.bound.reserve(nominal.points.size());
  for (std::size_t k = 0; k < nominal.points.size(); ++k) {
    m.points.push_back(motion.apply(nominal.points[k]));
    m.bound.push_back(nominal.distance[k] - (m.points.back() - nominal.points[k]).norm());
  }
  m.order.resize(m.points.size());
  std::iota(m.order.begin(), m.order.end(), std::size_t{0});
  std::sort(m.order.begin(), m.order.end(), [&](std::size_t a, std::size_t b) {
    return m.bound[a] < m.bound[b] || (m.bound[a] == m.bound[b] && a < b);
  });
  return m;
}

/// min_k sd(p_k + u·a) over a pad whose points move along `a`, querying only the points whose
/// distance bound could beat the best so far. Each point keeps its tightest bound: its value at the
/// last travel it was queried at, minus the travel since (1-Lipschitz), or its moved_pad() bound
/// minus |u|. As the travel converges the bounds tighten and only points near the minimum are
/// queried again. Each point's last closest point is kept: the contacts at the final travel reuse
/// those queried there (the same point and hint give the same closest point).
class ClosingSearch {
 public:
  ClosingSearch(const StabilityObject& object, const MovedPad& pad, const Eigen::Vector3d& a)
      : object_(object),
        pad_(pad),
        a_(a),
        at_(pad.points.size(), 0.0),
        value_(pad.points.size(), HUGE_VAL),
        known_(pad.points.size(), false),
        closest_(pad.points.size()) {}

  double min_distance_at(double u) {
    double best = HUGE_VAL;
    if (argmin_ < pad_.points.size()) best = query(argmin_, u);
    for (const std::size_t k : pad_.order) {
      if (pad_.bound[k] - std::abs(u) >= best) break;  // and so every later point's initial bound
      if (k == argmin_) continue;
      if (known_[k] && value_[k] - std::abs(u - at_[k]) >= best) continue;
      const double v = query(k, u);
      if (v < best) {
        best = v;
        argmin_ = k;
      }
    }
    return best;
  }

  /// Point k's closest point if it was last queried at travel u exactly, else null.
  [[nodiscard]] const ClosestPoint* closest_at(std::size_t k, double u) const {
    return known_[k] && at_[k] == u ? &closest_[k] : nullptr;
  }

 private:
  double query(std::size_t k, double u) {
    const Eigen::Vector3d p = pad_.points[k] + u * a_;
    at_[k] = u;
    closest_[k] = stability_detail::closest_point(object_, p, (*pad_.face)[k]);
    value_[k] = stability_detail::signed_distance_from(object_, p, closest_[k]);
    known_[k] = true;
    return value_[k];
  }

  const StabilityObject& object_;
  const MovedPad& pad_;
  Eigen::Vector3d a_;
  std::vector<double> at_;
  std::vector<double> value_;
  std::vector<bool> known_;
  std::vector<ClosestPoint> closest_;
  std::size_t argmin_ = static_cast<std::size_t>(-1);
};

/// The closing travel u along `a` at which the pad's smallest signed distance is `target`:
/// sphere tracing (a step of the distance error never overshoots a 1-Lipschitz minimum), sped up
/// by the observed slope once two values are known.
double reclose(const MovedPad& m, double target, ClosingSearch& search) {
  if (m.points.empty()) return 0;
  double u = 0;
  double g = search.min_distance_at(u);
  double prev_u = u;
  double prev_g = g;
  for (int it = 0; it < 40 && std::abs(g - target) > 1e-4; ++it) {
    double slope = 1;
    if (it > 0 && u != prev_u) slope = std::clamp((prev_g - g) / (u - prev_u), 0.2, 1.0);
    prev_u = u;
    prev_g = g;
    u += (g - target) / slope;
    g = search.min_distance_at(u);
  }
  return u;
}

/// One perturbed execution: min_n of the re-closed grasp.
double sample_stability(const StabilityObject& object, const StabilityGrasp& grasp, const StabilityOptions& options,
                        const RobustnessOptions& robustness, const std::array<NominalPad, 2>& nominal, int i) {
  const RigidTransform motion = perturbation(grasp.gripper_pose, robustness, i);
  stability_detail::PullProblem problem;
  problem.com = object.centre_of_mass();
  problem.lever_scale_mm = std::max(1.0, object.size_mm());
  problem.frame = motion.rotation * grasp.pads[0].frame.rotation;
  for (std::size_t j = 0; j < 2; ++j) {
    const PlacedPad& pad = grasp.pads[j];
    const Eigen::Vector3d closing = -(motion.rotation * pad.opening);
    problem.closing[j] = closing;
    const MovedPad m = moved_pad(nominal[j], motion);
    ClosingSearch search(object, m, closing);
    const double u = reclose(m, nominal[j].press, search);
    const Eigen::Matrix3d rotation = motion.rotation * pad.frame.rotation;
    // Contacts in pad order, as grasp_stability lists them (the LP's tie-breaks follow the order).
    std::vector<std::size_t> candidates;
    for (const std::size_t k : m.order) {
      if (m.bound[k] - std::abs(u) > options.compliance_mm) break;
      candidates.push_back(k);
    }
    std::sort(candidates.begin(), candidates.end());
    for (const std::size_t k : candidates) {
      const Eigen::Vector3d p = m.points[k] + u * closing;
      const Eigen::Vector3d normal = pad.normals.empty() ? rotation.col(2) : Eigen::Vector3d(rotation * pad.normals[k]);
      const ClosestPoint* known = search.closest_at(k, u);
      const StabilityObject::Query q = known != nullptr ? stability_detail::query_from(object, p, *known, normal)
                                                        : object.query(p, normal, (*m.face)[k]);
      if (q.signed_distance_mm <= options.compliance_mm) problem.contacts.push_back({p, q.normal, static_cast<int>(j)});
    }
  }
  return stability_detail::finish(problem, options).min_n;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double rank = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

RobustnessResult grasp_robustness(const StabilityObject& object, const StabilityGrasp& grasp,
                                  const StabilityOptions& options, const RobustnessOptions& robustness) {
  validate_stability_options(options);
  validate_robustness_options(robustness);
  stability_detail::validate_grasp(grasp);
  RobustnessResult out;
  out.samples = robustness.samples;
  out.sigma_mm = robustness.sigma_mm;
  out.sigma_deg = robustness.sigma_deg;
  out.threshold_n = robustness.threshold_n;
  if (robustness.samples == 0) return out;
  const std::array<NominalPad, 2> nominal{nominal_pad(object, grasp.pads[0]), nominal_pad(object, grasp.pads[1])};
  out.min_n.assign(static_cast<std::size_t>(robustness.samples), 0.0);
  parallel_for(out.min_n.size(), options.threads, [&](std::size_t i) {
    out.min_n[i] = sample_stability(object, grasp, options, robustness, nominal, static_cast<int>(i));
  });
  const auto n = static_cast<double>(out.min_n.size());
  out.hold_fraction = static_cast<double>(std::count_if(out.min_n.begin(), out.min_n.end(),
                                                        [&](double v) { return v >= robustness.threshold_n; })) /
                      n;
  out.mean_min_n = std::accumulate(out.min_n.begin(), out.min_n.end(), 0.0) / n;
  out.p10_min_n = percentile(out.min_n, 0.1);
  return out;
}

}  // namespace tipforge
