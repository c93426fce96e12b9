// The pull LPs with GLPK's primal simplex (the only translation unit that sees glpk.h besides the
// per-thread cleanup in robustness.cpp).
//
// Variables: λ_ke ≥ 0 for edge e of contact k's linearised cone, the finger loads L_1, L_2 ≥ 0 and
// the pull s ≥ 0. Rows: Σ λ·f + s·d = 0 (3), Σ λ·(r × f)/ℓ = 0 (3, ℓ the lever scale, keeps
// moments in force units), Σ_{k ∈ j} λ·(f · c_j) − L_j = 0 (2, c_j the closing direction),
// L_1 + L_2 = 2F. Maximise s.
//
// Thousands of contacts give tens of thousands of cone columns, but an optimal basis has 9. The LP
// is therefore solved by column generation (delayed column generation, exact): GLPK solves a
// restricted problem over the columns added so far; the row duals π price every column in closed
// form (π·A_ke = f_ke · w_k, w_k = π_f + (π_m × r_k)/ℓ + π_Lj c_j, three dot products per contact);
// the most violated columns are added until none prices out, which proves the restricted optimum
// optimal for the whole LP. Feasibility comes first (phase 1: artificial columns on every row,
// minimise their sum, priced the same way); it does not depend on the pull direction, so it is
// done once per grasp, and each of the six directions then changes only s's column and continues
// from the previous basis.

#include "stability_internal.hpp"

#include "tipforge/core/constants.hpp"
#include "tipforge/core/errors.hpp"

#include "tipforge/lp/glpk_environment.hpp"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

namespace tipforge::stability_detail {
namespace {

constexpr int row_count = 9;
constexpr int artificial_count = 2 * 8 + 1;  // ± on the eight zero rows, + on L_1 + L_2 = 2F
constexpr int columns_per_round = 8;
constexpr int max_rounds = 400;

struct ProblemDeleter {
  void operator()(glp_prob* lp) const { glp_delete_prob(lp); }
};
using Problem = std::unique_ptr<glp_prob, ProblemDeleter>;

Problem new_problem() {
  release_glpk_at_thread_exit();
  return Problem(glp_create_prob());
}

/// Silences GLPK's terminal output for one scope and restores the caller's setting.
class QuietGlpk {
 public:
  QuietGlpk() : previous_(glp_term_out(GLP_OFF)) {}
  ~QuietGlpk() { glp_term_out(previous_); }
  QuietGlpk(const QuietGlpk&) = delete;
  QuietGlpk& operator=(const QuietGlpk&) = delete;

 private:
  int previous_;
};

/// A contact's cone in closed form: edge e's force on the object is −n + μ(cos φ_e u + sin φ_e v).
struct Cone {
  Eigen::Vector3d n;
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  Eigen::Vector3d r;  // lever arm / ℓ
  int finger = 0;
};

/// Tangent basis of a contact: u is finger 1's X^F (else Y^F) made orthogonal to n, so that for a
/// contact facing along Z^F the cone's edges include ± X^F and ± Y^F exactly.
Cone make_cone(const Contact& c, const PullProblem& problem) {
  Cone k;
  k.n = c.normal;
  k.u = problem.frame.col(0) - problem.frame.col(0).dot(c.normal) * c.normal;
  if (k.u.norm() < 0.3) k.u = problem.frame.col(1) - problem.frame.col(1).dot(c.normal) * c.normal;
  k.u.normalize();
  k.v = c.normal.cross(k.u);
  k.r = (c.point - problem.com) / problem.lever_scale_mm;
  k.finger = c.finger;
  return k;
}

class ColumnGeneration {
 public:
  ColumnGeneration(const PullProblem& problem, const StabilityOptions& options)
      : problem_(problem), edges_(options.cone_edges), mu_(options.friction), lp_(new_problem()) {
    cones_.reserve(problem.contacts.size());
    for (const Contact& c : problem.contacts) cones_.push_back(make_cone(c, problem));
    for (int e = 0; e < edges_; ++e) {
      const double phi = 2.0 * pi * e / edges_;
      cos_.push_back(std::cos(phi));
      sin_.push_back(std::sin(phi));
    }
    glp_col_.assign(cones_.size() * static_cast<std::size_t>(edges_), 0);
    glp_init_smcp(&parm_);
    parm_.msg_lev = GLP_MSG_OFF;
    parm_.presolve = GLP_OFF;
    build_base(options.grip_force_n);
  }

  /// Phase 1: false when no equilibrium exists with all columns (for s ≥ 0 along the current d).
  /// Ends once the artificials' sum is negligible, or when no column prices out and the sum is
  /// within GLPK's feasibility tolerance.
  bool feasible() {
    glp_set_obj_dir(lp_.get(), GLP_MIN);
    for (int a = 1; a <= artificial_count; ++a) {
      glp_set_col_bnds(lp_.get(), a, GLP_LO, 0.0, 0.0);
      glp_set_obj_coef(lp_.get(), a, 1.0);
    }
    glp_set_obj_coef(lp_.get(), s_col_, 0.0);
    const double negligible = 1e-10 * (1.0 + rhs_);
    const double tolerance = 1e-6 * (1.0 + rhs_);
    for (int round = 0;; ++round) {
      solve("feasibility");
      if (glp_get_status(lp_.get()) != GLP_OPT) throw error("feasibility", glp_get_status(lp_.get()));
      const double sum = glp_get_obj_val(lp_.get());
      if (sum <= negligible) break;
      if (!add_columns(+1.0, round)) {  // min: a column enters when π·A > 0
        if (sum > tolerance) return false;
        break;
      }
    }
    for (int a = 1; a <= artificial_count; ++a) {
      glp_set_obj_coef(lp_.get(), a, 0.0);
      glp_set_col_bnds(lp_.get(), a, GLP_FX, 0.0, 0.0);
    }
    glp_set_obj_dir(lp_.get(), GLP_MAX);
    glp_set_obj_coef(lp_.get(), s_col_, 1.0);
    return true;
  }

  /// Phase 2 for one direction (after feasible()). A restriction that lost feasibility when the
  /// artificials were fixed at 0 (they were only negligible) goes back to phase 1 for columns.
  std::pair<LpStatus, double> maximise(const Eigen::Vector3d& d, const char* name) {
    std::array<int, 4> ind{0, 1, 2, 3};
    std::array<double, 4> val{0, d.x(), d.y(), d.z()};
    glp_set_mat_col(lp_.get(), s_col_, 3, ind.data(), val.data());
    int restored = 0;
    for (int round = 0;; ++round) {
      solve(name);
      const int status = glp_get_status(lp_.get());
      if (status == GLP_UNBND) return {LpStatus::unbounded, HUGE_VAL};  // a restriction's ray is the LP's
      if (status == GLP_NOFEAS && restored++ < 3) {
        if (!feasible()) return {LpStatus::infeasible, 0.0};
        continue;
      }
      if (status != GLP_OPT) throw error(name, status);
      if (!add_columns(-1.0, round)) return {LpStatus::optimal, std::max(0.0, glp_get_col_prim(lp_.get(), s_col_))};
    }
  }

  [[nodiscard]] std::size_t columns() const { return glp_col_.size(); }
  [[nodiscard]] std::size_t generated() const { return added_; }
  [[nodiscard]] int iterations() const { return glp_get_it_cnt(lp_.get()); }

 private:
  void build_base(double grip) {
    glp_prob* lp = lp_.get();
    glp_add_rows(lp, row_count);
    for (int r = 1; r <= 8; ++r) glp_set_row_bnds(lp, r, GLP_FX, 0.0, 0.0);
    rhs_ = 2.0 * grip;
    glp_set_row_bnds(lp, 9, GLP_FX, rhs_, rhs_);
    glp_add_cols(lp, artificial_count + 3);
    for (int a = 0; a < artificial_count; ++a) {
      const int row = a < 16 ? 1 + a / 2 : 9;
      std::array<int, 2> ind{0, row};
      std::array<double, 2> val{0, (a < 16 && a % 2 == 1) ? -1.0 : 1.0};
      glp_set_mat_col(lp, a + 1, 1, ind.data(), val.data());
    }
    const int l1 = artificial_count + 1;
    const int l2 = artificial_count + 2;
    s_col_ = artificial_count + 3;
    std::array<int, 3> ind{0, 7, 9};
    std::array<double, 3> val{0, -1.0, 1.0};
    glp_set_mat_col(lp, l1, 2, ind.data(), val.data());
    ind[1] = 8;
    glp_set_mat_col(lp, l2, 2, ind.data(), val.data());
    for (int c = 1; c <= s_col_; ++c) glp_set_col_bnds(lp, c, GLP_LO, 0.0, 0.0);
    glp_std_basis(lp);
  }

  /// GLPK's primal simplex from the current basis; on a failure (a changed column spoilt the warm
  /// basis, or a numerical breakdown) again from the standard basis, then with the problem scaled.
  void solve(const char* name) {
    int rc = glp_simplex(lp_.get(), &parm_);
    for (int attempt = 0; rc != 0 && attempt < 2; ++attempt) {
      if (attempt == 1) glp_scale_prob(lp_.get(), GLP_SF_AUTO);
      glp_std_basis(lp_.get());
      rc = glp_simplex(lp_.get(), &parm_);
    }
    if (rc != 0) {
      throw SolverError("stability: GLPK's simplex failed (glp_simplex returned " + std::to_string(rc) +
                        ") on the pull LP (" + name + ")");
    }
  }

  static SolverError error(const char* name, int status) {
    return SolverError("stability: GLPK ended the pull LP (" + std::string(name) + ") with status " +
                       std::to_string(status) + " (expected optimal or unbounded)");
  }

  /// Adds the columns whose reduced cost violates optimality most (sign +1: π·A > tol enters, the
  /// feasibility phase minimises; −1: π·A < −tol enters, the pull phase maximises). False when none
  /// does: the restricted optimum is optimal for every column.
  bool add_columns(double sign, int round) {
    std::array<double, row_count + 1> pi{};
    double scale = 1;
    for (int r = 1; r <= row_count; ++r) {
      pi[static_cast<std::size_t>(r)] = glp_get_row_dual(lp_.get(), r);
      scale = std::max(scale, std::abs(pi[static_cast<std::size_t>(r)]));
    }
    const double tolerance = 1e-9 * scale;
    const Eigen::Vector3d pf(pi[1], pi[2], pi[3]);
    const Eigen::Vector3d pm(pi[4], pi[5], pi[6]);
    candidates_.clear();
    for (std::size_t k = 0; k < cones_.size(); ++k) {
      const Cone& c = cones_[k];
      const Eigen::Vector3d& closing = problem_.closing[static_cast<std::size_t>(c.finger)];
      // π·A_ke = f_ke · w with w = π_f + (π_m × r)/ℓ + π_L c_j (r already divided by ℓ).
      const Eigen::Vector3d w = pf + pm.cross(c.r) + pi[7 + static_cast<std::size_t>(c.finger)] * closing;
      const double wn = -c.n.dot(w);
      const double wu = mu_ * c.u.dot(w);
      const double wv = mu_ * c.v.dot(w);
      int best = -1;
      double best_violation = tolerance;
      for (int e = 0; e < edges_; ++e) {
        const double violation =
            sign * (wn + cos_[static_cast<std::size_t>(e)] * wu + sin_[static_cast<std::size_t>(e)] * wv);
        if (violation > best_violation &&
            glp_col_[k * static_cast<std::size_t>(edges_) + static_cast<std::size_t>(e)] == 0) {
          best_violation = violation;
          best = e;
        }
      }
      if (best >= 0)
        candidates_.emplace_back(-best_violation,
                                 k * static_cast<std::size_t>(edges_) + static_cast<std::size_t>(best));
    }
    if (candidates_.empty()) return false;
    if (round >= max_rounds) {  // never expected: fall back to every column (still exact)
      add_all();
      return true;
    }
    const std::size_t take = std::min<std::size_t>(candidates_.size(), columns_per_round);
    std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(take), candidates_.end());
    for (std::size_t i = 0; i < take; ++i) add(candidates_[i].second);
    return true;
  }

  void add_all() {
    for (std::size_t id = 0; id < glp_col_.size(); ++id) {
      if (glp_col_[id] == 0) add(id);
    }
  }

  void add(std::size_t id) {
    const std::size_t k = id / static_cast<std::size_t>(edges_);
    const auto e = static_cast<std::size_t>(id % static_cast<std::size_t>(edges_));
    const Cone& c = cones_[k];
    const Eigen::Vector3d f = -c.n + mu_ * (cos_[e] * c.u + sin_[e] * c.v);
    const Eigen::Vector3d m = c.r.cross(f);
    std::array<int, 8> ind{0, 1, 2, 3, 4, 5, 6, 7 + c.finger};
    std::array<double, 8> val{0,     f.x(), f.y(), f.z(),
                              m.x(), m.y(), m.z(), f.dot(problem_.closing[static_cast<std::size_t>(c.finger)])};
    const int col = glp_add_cols(lp_.get(), 1);
    glp_set_mat_col(lp_.get(), col, 7, ind.data(), val.data());
    glp_set_col_bnds(lp_.get(), col, GLP_LO, 0.0, 0.0);
    glp_col_[id] = col;
    ++added_;
  }

  const PullProblem& problem_;
  int edges_;
  double mu_;
  Problem lp_;
  glp_smcp parm_{};
  std::vector<Cone> cones_;
  std::vector<double> cos_;
  std::vector<double> sin_;
  std::vector<int> glp_col_;  // per cone column (k·E + e): its GLPK column, 0 while absent
  std::vector<std::pair<double, std::size_t>> candidates_;
  std::size_t added_ = 0;
  double rhs_ = 0;
  int s_col_ = 0;
};

}  // namespace

PullSolution solve_pulls(const PullProblem& problem, const StabilityOptions& options) {
  const QuietGlpk quiet;
  PullSolution out;
  ColumnGeneration lp(problem, options);
  out.columns = lp.columns();
  if (!lp.feasible()) {
    out.status.fill(LpStatus::infeasible);
    out.value.fill(0.0);
    out.iterations = lp.iterations();
    return out;
  }
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector3d d = problem.frame.col(k / 2);
    if (k % 2 == 1) d = -d;
    const auto ku = static_cast<std::size_t>(k);
    std::tie(out.status[ku], out.value[ku]) = lp.maximise(d, pull_direction_name(static_cast<PullDirection>(k)));
  }
  out.iterations = lp.iterations();
  out.generated = lp.generated();
  return out;
}

}  // namespace tipforge::stability_detail
