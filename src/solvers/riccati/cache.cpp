// The riccati IPM's problem cache and structure detection: which parts of the data are the
// ones of the previous solve (and so already validated and analysed), the nonzero structure of
// A, G and D, the diagonal weights, the equality basis, and the workspace sized to the problem.
#include "solvers/riccati/ipm.hpp"

#include <algorithm>
#include <cstring>
#include <initializer_list>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {
namespace {

/// Orthonormal bases of range(E') (Yb, with E' = Yb R) and of null(E) (Zb), by modified
/// Gram-Schmidt applied twice; false when E is (numerically) rank deficient.
bool equality_basis(const ocp::EqualityMatrix& E, StageCache& S) {
  const int ne = static_cast<int>(E.rows());
  const double tiny = 1e-10 * std::max(1.0, inf_norm(E));
  S.Yb.setZero(kInputs, ne);
  S.Zb.setZero(kInputs, kInputs - ne);  // sized before any early return
  EqSquare R = EqSquare::Zero(ne, ne);
  for (int i = 0; i < ne; ++i) {
    InputVector v = E.row(i).transpose();
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < i; ++j) {
        const double c = S.Yb.col(j).dot(v);
        R(j, i) += c;
        v -= c * S.Yb.col(j);
      }
    }
    R(i, i) = v.norm();
    if (!(R(i, i) > tiny)) return false;
    S.Yb.col(i) = v / R(i, i);
  }
  S.Rinv = R.triangularView<Eigen::Upper>().solve(EqSquare::Identity(ne, ne));
  S.RinvT = S.Rinv.transpose();
  const int nz = kInputs - ne;
  int found = 0;
  for (int c = 0; c < kInputs && found < nz; ++c) {
    InputVector v = InputVector::Unit(c);
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < ne; ++j) v -= S.Yb.col(j).dot(v) * S.Yb.col(j);
      for (int j = 0; j < found; ++j) v -= S.Zb.col(j).dot(v) * S.Zb.col(j);
    }
    if (v.norm() > 1e-3) S.Zb.col(found++) = v.normalized();
  }
  if (found != nz) return false;
  S.T.leftCols(nz) = S.Zb;
  S.T.rightCols(ne) = S.Yb;
  S.Pe.setZero();
  S.Pe.leftCols(ne) = -(S.Yb * S.RinvT);
  S.Nu.setZero();
  S.Nu.topRows(ne) = -(S.Rinv * S.Yb.transpose());
  S.nz = nz;
  return true;
}

}  // namespace

void SparseStateMatrix::assign(const StateMatrix& A) {
  int p = 0;
  upper = true;
  for (int j = 0; j < kStates; ++j) {
    start[j] = p;
    for (int i = 0; i < kStates; ++i) {
      if (A(i, j) == 0.0) continue;
      row[p] = i;
      val[p++] = A(i, j);
      upper = upper && i <= j;
    }
  }
  start[kStates] = p;
}

void RiccatiIpm::compare_cached(const OcpQp& qp) {
  checked_.clear();
  if (qp.horizon < 1 || static_cast<int>(qp.stages.size()) < qp.horizon + 1) return;
  const int N = qp.horizon;
  checked_.resize(static_cast<std::size_t>(N + 1));  // capacity: largest N + 1 seen
  const auto same = [](const auto& a, const auto& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
  };
  for (int k = 0; k <= N && k < static_cast<int>(stages_.size()); ++k) {
    const Stage& st = qp.stages[k];
    const StageWork& S = stages_[k];
    std::uint8_t c = 0;
    if (S.weights_valid && same(st.Q, S.Q_seen) && same(st.R, S.R_seen)) c |= ocp::kCheckedWeights;
    if (k < N && S.structure_valid && same(st.A, S.A_seen) && same(st.B, S.B_seen) &&
        same(st.E, S.E_seen)) {
      c |= ocp::kCheckedDynamics;
    }
    checked_[k] = c;
  }
}

void RiccatiIpm::reserve(int N) {
  if (N < 1) return;
  if (static_cast<int>(stages_.size()) < N + 1) {
    // Copies of one zeroed stage: every page of the workspace is touched here, not in a solve.
    StageWork zero;
    std::memset(static_cast<void*>(&zero), 0, sizeof(zero));
    stages_.resize(static_cast<std::size_t>(N + 1), zero);
  }
  checked_.reserve(static_cast<std::size_t>(N + 1));
  if (options_.active_set_shortcut) shortcut().reserve(N);
}

RiccatiIpm& RiccatiIpm::shortcut() {
  if (!shortcut_) {
    RiccatiOptions inner = options_;
    inner.active_set_shortcut = false;
    shortcut_ = std::make_unique<RiccatiIpm>(settings_, inner);
  }
  return *shortcut_;
}

void RiccatiIpm::load_data(const OcpQp& qp) {
  N_ = qp.horizon;
  if (static_cast<int>(stages_.size()) < N_ + 1) stages_.resize(N_ + 1);
  num_inequalities_ = 0;
  equality_rank_ok_ = true;
  scale_dual_ = 1.0;
  scale_primal_ = std::max(1.0, inf_norm(qp.x0));
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    const bool has_input = k < N_;
    load_bounds(S.xl, st.x_lb, k >= 1);
    load_bounds(S.xu, st.x_ub, k >= 1);
    load_bounds(S.ul, st.u_lb, has_input);
    load_bounds(S.uu, st.u_ub, has_input);
    const int ng = st.num_general();
    // Sized only: initialize, compute_residuals, factorize, build_rhs and recover_inequalities
    // assign every entry of these before anything reads them.
    for (auto* v : {&S.r_g, &S.r_w, &S.d_eff, &S.beta_eff, &S.beta_g, &S.beta_s, &S.dt,
                    &S.dlam, &S.ds, &S.dlam_s}) {
      v->resize(ng);
    }
    for (auto* v : {&S.t, &S.lam, &S.s, &S.lam_s, &S.soft_mask, &S.corr, &S.corr_s}) v->resize(ng);
    for (int i = 0; i < ng; ++i) {
      S.soft_mask(i) = st.soft(i) > 0.0 ? 1.0 : 0.0;
      S.t(i) = S.lam(i) = S.s(i) = S.lam_s(i) = S.corr(i) = S.corr_s(i) = 0.0;
    }
    const int ne = has_input ? st.num_equality() : 0;
    if (!(checked_[k] & ocp::kCheckedWeights)) {
      S.Q_seen = st.Q;
      S.R_seen = st.R;
      S.q_diag = StateMatrix(st.Q.diagonal().asDiagonal()) == st.Q;
      S.r_diag = InputSquare(st.R.diagonal().asDiagonal()) == st.R;
      S.weights_valid = true;
    }
    if (has_input) {
      if (!(checked_[k] & ocp::kCheckedDynamics)) {
        S.T.setIdentity();
        S.nz = kInputs;
        S.structure_eq_ok = ne == 0 || equality_basis(st.E, S);
        S.As.assign(st.A);
        S.BT.noalias() = st.B.lazyProduct(S.T);
        S.A_seen = st.A;
        S.B_seen = st.B;
        S.E_seen = st.E;
        S.structure_valid = true;
      }
      if (!S.structure_eq_ok) equality_rank_ok_ = false;
    } else {
      S.T.setIdentity();
      S.nz = kInputs;
      S.structure_valid = false;  // T and nz no longer match A_seen, B_seen, E_seen
    }
    // The columns of G and D with a nonzero (G and D are row-major: one pass over the rows).
    bool g_nonzero[kStates] = {}, d_nonzero[kInputs] = {};
    for (int r = 0; r < ng; ++r) {
      for (int j = 0; j < kStates; ++j) g_nonzero[j] = g_nonzero[j] || st.G(r, j) != 0.0;
      if (has_input) {
        for (int j = 0; j < kInputs; ++j) d_nonzero[j] = d_nonzero[j] || st.D(r, j) != 0.0;
      }
    }
    S.n_g_cols = S.n_d_cols = 0;
    for (int j = 0; j < kStates; ++j) {
      if (g_nonzero[j]) S.g_cols[S.n_g_cols++] = j;
    }
    for (int j = 0; j < kInputs; ++j) {
      if (d_nonzero[j]) S.d_cols[S.n_d_cols++] = j;
    }
    S.Gc.resize(ng, S.n_g_cols);
    for (int a = 0; a < S.n_g_cols; ++a) S.Gc.col(a) = st.G.col(S.g_cols[a]);
    S.Dc.resize(ng, S.n_d_cols);
    for (int a = 0; a < S.n_d_cols; ++a) S.Dc.col(a) = st.D.col(S.d_cols[a]);
    for (auto* v : {&S.r_eq, &S.rhs_eq, &S.acc_nu}) v->resize(ne);  // assigned before read
    S.nu.resize(ne);
    S.nu_lin.resize(ne);
    for (int i = 0; i < ne; ++i) {
      S.nu(i) = S.nu_lin(i) = 0.0;
    }
    S.x.setZero();
    S.u.setZero();
    S.pi.setZero();
    S.dx.setZero();
    S.du.setZero();
    S.pi_lin.setZero();
    S.r_dyn.setZero();

    num_inequalities_ += static_cast<int>(S.xl.mask.sum() + S.xu.mask.sum() + S.ul.mask.sum() +
                                          S.uu.mask.sum() + S.soft_mask.sum()) + ng;
    scale_dual_ = std::max({scale_dual_, inf_norm(st.q), has_input ? inf_norm(st.r) : 0.0});
    scale_primal_ = std::max({scale_primal_, has_input ? inf_norm(st.b) : 0.0,
                              inf_norm(st.g), ne > 0 ? inf_norm(st.e) : 0.0,
                              inf_norm(S.xl.bound), inf_norm(S.xu.bound), inf_norm(S.ul.bound),
                              inf_norm(S.uu.bound)});
  }
  terminal_ = TerminalWork{};
  terminal_.active = qp.terminal.active;
  if (terminal_.active) {
    ++num_inequalities_;
    scale_primal_ = std::max(scale_primal_, std::abs(qp.terminal.level));
  }
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
