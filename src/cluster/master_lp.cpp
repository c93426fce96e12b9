// GLPK restricted master problem (master_lp.hpp).

#include "master_lp.hpp"

#include "tipforge/lp/glpk_environment.hpp"

#include <glpk.h>

#include <vector>

namespace tipforge::cluster_detail {

struct MasterLp::Impl {
  glp_prob* lp = nullptr;
  int artificials = 0;
};

MasterLp::MasterLp(int n, int k, double big_m) : impl_(std::make_unique<Impl>()), n_(n) {
  release_glpk_at_thread_exit();
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  impl_->lp = lp;
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, n + 1);
  for (int i = 1; i <= n; ++i) glp_set_row_bnds(lp, i, GLP_FX, 1.0, 1.0);
  glp_set_row_bnds(lp, n + 1, GLP_FX, static_cast<double>(k), static_cast<double>(k));
  // Artificials: one per area row, and ±1 on the row Σ x = K.
  const int first = glp_add_cols(lp, n + 2);
  for (int a = 0; a < n + 2; ++a) {
    const int col = first + a;
    int index[2] = {0, a < n ? a + 1 : n + 1};
    double value[2] = {0.0, a == n + 1 ? -1.0 : 1.0};
    glp_set_mat_col(lp, col, 1, index, value);
    glp_set_col_bnds(lp, col, GLP_LO, 0.0, 0.0);
    glp_set_obj_coef(lp, col, big_m);
  }
  impl_->artificials = n + 2;
}

MasterLp::~MasterLp() {
  glp_delete_prob(impl_->lp);
}

void MasterLp::add_column(const std::vector<int>& members, double cost) {
  glp_prob* lp = impl_->lp;
  const int col = glp_add_cols(lp, 1);
  std::vector<int> index(members.size() + 2, 0);
  std::vector<double> value(members.size() + 2, 1.0);
  for (std::size_t m = 0; m < members.size(); ++m) index[m + 1] = members[m] + 1;
  index[members.size() + 1] = n_ + 1;
  glp_set_mat_col(lp, col, static_cast<int>(members.size()) + 1, index.data(), value.data());
  glp_set_col_bnds(lp, col, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(lp, col, cost);
  ++columns_;
}

bool MasterLp::solve(MasterSolution& out) {
  glp_prob* lp = impl_->lp;
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.meth = GLP_PRIMAL;
  parm.tol_bnd = 1e-9;
  parm.tol_dj = 1e-9;
  if (glp_simplex(lp, &parm) != 0 || glp_get_status(lp) != GLP_OPT) {
    // A warm start can fail on a degenerate basis; retry once from the standard basis.
    glp_std_basis(lp);
    if (glp_simplex(lp, &parm) != 0 || glp_get_status(lp) != GLP_OPT) return false;
  }
  out.objective = glp_get_obj_val(lp);
  out.pi.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) out.pi[static_cast<std::size_t>(i)] = glp_get_row_dual(lp, i + 1);
  out.mu = glp_get_row_dual(lp, n_ + 1);
  out.artificial = 0.0;
  for (int a = 1; a <= impl_->artificials; ++a) out.artificial += glp_get_col_prim(lp, a);
  out.x.resize(static_cast<std::size_t>(columns_));
  for (int c = 0; c < columns_; ++c)
    out.x[static_cast<std::size_t>(c)] = glp_get_col_prim(lp, impl_->artificials + c + 1);
  return true;
}

bool central_duals(int n, int k, const std::vector<DualColumn>& columns, double objective, double cap,
                   MasterSolution& out) {
  release_glpk_at_thread_exit();
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  // Structural variables: π_1 … π_n, μ, δ.
  glp_add_cols(lp, n + 2);
  for (int j = 1; j <= n + 1; ++j) glp_set_col_bnds(lp, j, GLP_FR, 0.0, 0.0);
  glp_set_col_bnds(lp, n + 2, GLP_DB, 0.0, cap);
  glp_set_obj_coef(lp, n + 2, 1.0);
  const int rows = static_cast<int>(columns.size()) + 1;
  glp_add_rows(lp, rows);
  std::vector<int> index;
  std::vector<double> value;
  for (int r = 0; r < rows - 1; ++r) {
    const DualColumn& c = columns[static_cast<std::size_t>(r)];
    index.assign(1, 0);
    for (int m : *c.members) index.push_back(m + 1);
    index.push_back(n + 1);
    if (!c.support) index.push_back(n + 2);
    value.assign(index.size(), 1.0);
    glp_set_mat_row(lp, r + 1, static_cast<int>(index.size()) - 1, index.data(), value.data());
    glp_set_row_bnds(lp, r + 1, GLP_UP, 0.0, c.cost);
  }
  index.assign(1, 0);
  value.assign(1, 0.0);
  for (int j = 1; j <= n + 1; ++j) {
    index.push_back(j);
    value.push_back(j <= n ? 1.0 : static_cast<double>(k));
  }
  glp_set_mat_row(lp, rows, n + 1, index.data(), value.data());
  glp_set_row_bnds(lp, rows, GLP_LO, objective, 0.0);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.tol_bnd = 1e-9;
  parm.tol_dj = 1e-9;
  const bool ok = glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT;
  if (ok) {
    out.pi.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) out.pi[static_cast<std::size_t>(i)] = glp_get_col_prim(lp, i + 1);
    out.mu = glp_get_col_prim(lp, n + 1);
    out.objective = glp_get_col_prim(lp, n + 2);  // the slack reached
  }
  glp_delete_prob(lp);
  return ok;
}

}  // namespace tipforge::cluster_detail
