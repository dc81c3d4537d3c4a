// The riccati backend's interior point method (see riccati_ipm.hpp and riccati_solver.hpp).
//
// Every inequality is written as c(z) + t = 0 with a slack t >= 0 and a multiplier lam >= 0
// (infeasible start: c(z) + t = r need not be zero before convergence). A Newton step of the
// perturbed KKT system, lam * t = sigma * mu, eliminates dt and dlam row by row:
//   dlam = (lam / t) * dc + beta,   beta = (lam * r - r_c) / t,   r_c = lam * t + corr - sigma mu,
// which adds (lam / t) a a' to the Hessian and a * (lam + beta) to the gradient of the stage
// that row a belongs to. A soft row also carries its slack s >= 0 (multiplier lam_s) and the
// stationarity w - lam - lam_s = 0; s is eliminated per row, giving the effective weight
// 1 / (t / lam + s / lam_s). The terminal ellipsoid adds 2 lam_T P (Hessian of the Lagrangian)
// plus (lam_T / t_T) grad grad'. What is left is an equality-constrained LQ problem in
// (dx, du), solved by one square-root Riccati recursion (see factorize) whose dynamics
// multipliers are the new pi and whose per-stage input equalities are eliminated exactly (the
// inputs in the basis [null(E) range(E')], the range part fixed by the equality).
#include "riccati_ipm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {
namespace {

template <int n>
void load_bounds(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& bound, bool enabled) {
  for (int i = 0; i < n; ++i) {
    const bool finite = enabled && std::isfinite(bound(i));
    blk.mask(i) = finite ? 1.0 : 0.0;
    blk.bound(i) = finite ? bound(i) : 0.0;
  }
  // beta, dt, dlam and w are assigned in full (build_rhs, recover_inequalities, factorize)
  // before anything reads them; r is not assigned for the blocks that do not exist (x at
  // k = 0, u at k = N) and stays zero there.
  blk.t.setOnes();
  blk.lam.setZero();
  blk.r.setZero();
  blk.corr.setZero();
}

/// Slack and multiplier from the current z: t = max(-sgn (z - bound), floor), lam = mu / t.
/// With a dual warm start lam_ws (may be null), lam = max(lam_ws, mu / t).
template <int n>
void init_bounds(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& z, double sgn,
                 double floor, double mu, const Eigen::Matrix<double, n, 1>* lam_ws) {
  for (int i = 0; i < n; ++i) {
    if (blk.mask(i) == 0.0) continue;
    blk.t(i) = std::max(-sgn * (z(i) - blk.bound(i)), floor);
    blk.lam(i) = mu / blk.t(i);
    if (lam_ws != nullptr && std::isfinite((*lam_ws)(i))) blk.lam(i) = std::max(blk.lam(i), (*lam_ws)(i));
  }
}

template <int n>
void bound_residual(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& z, double sgn) {
  blk.r = blk.mask.cwiseProduct(sgn * (z - blk.bound) + blk.t);
}

template <int n>
double bound_complementarity_sum(const BoundBlock<n>& blk) {
  return blk.mask.cwiseProduct(blk.t).cwiseProduct(blk.lam).sum();
}

template <int n>
double bound_complementarity_max(const BoundBlock<n>& blk) {
  return blk.mask.cwiseProduct(blk.t).cwiseProduct(blk.lam).maxCoeff();
}

/// The block's barrier weights, kept in blk.w for the products that follow.
template <int n>
const Eigen::Matrix<double, n, 1>& set_bound_weight(BoundBlock<n>& blk) {
  blk.w = blk.mask.cwiseProduct(blk.lam.cwiseQuotient(blk.t));
  return blk.w;
}


template <int n>
void bound_beta(BoundBlock<n>& blk, double sigma_mu) {
  const auto rc = blk.lam.cwiseProduct(blk.t) + blk.corr - Eigen::Matrix<double, n, 1>::Constant(sigma_mu);
  blk.beta = blk.mask.cwiseProduct((blk.lam.cwiseProduct(blk.r) - rc).cwiseQuotient(blk.t));
}

/// dt and dlam of sgn * (z - bound) + t = 0 for the primal direction dz.
template <int n>
void bound_recover(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& dz, double sgn) {
  const Eigen::Matrix<double, n, 1> a = sgn * dz;
  blk.dt = blk.mask.cwiseProduct(-blk.r - a);
  blk.dlam = blk.w.cwiseProduct(a) + blk.beta;
}

/// Largest alpha in (0, cap] with v + alpha dv >= 0.
template <typename V>
double step_to_boundary(const V& v, const V& dv, double cap) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv(i) < 0.0) cap = std::min(cap, -v(i) / dv(i));
  }
  return cap;
}

template <int n>
double bound_step(const BoundBlock<n>& blk, double cap) {
  cap = step_to_boundary(blk.t, blk.dt, cap);
  return step_to_boundary(blk.lam, blk.dlam, cap);
}

template <int n>
void bound_store_corrector(BoundBlock<n>& blk) {
  blk.corr = blk.dt.cwiseProduct(blk.dlam);
}

template <int n>
void bound_step_take(BoundBlock<n>& blk, double alpha) {
  blk.t += alpha * blk.dt;
  blk.lam += alpha * blk.dlam;
}

/// In-place Cholesky factor (lower triangle of A; the strict upper part is left as it was) of a
/// symmetric PSD matrix. The first `strict` pivots must be positive (the inputs: R~ + B'PB is
/// positive definite); a later pivot at or below 1e-14 times its diagonal entry is a direction
/// of zero curvature (a cost-to-go that is flat there) and gets a zero column. False on a
/// non-positive strict pivot or a NaN. Only the leading m x m block is factorised: the rest must
/// already be its own factor (the fixed inputs' unit pivots without coupling).
template <int n>
bool psd_cholesky(Eigen::Matrix<double, n, n>& A, int strict, int m = n) {
  for (int j = 0; j < m; ++j) {
    const double a_jj = A(j, j);
    double d = a_jj;
    for (int l = 0; l < j; ++l) d -= A(j, l) * A(j, l);
    if (!(d > 1e-14 * std::abs(a_jj))) {
      if (j < strict || std::isnan(d)) return false;
      for (int i = j; i < m; ++i) A(i, j) = 0.0;
      continue;
    }
    // 1 / sqrt(d) = sqrt(d) / d: the square root and the division run side by side.
    const double ljj = std::sqrt(d);
    const double inv = ljj * (1.0 / d);
    A(j, j) = ljj;
    for (int i = j + 1; i < m; ++i) {
      double v = A(i, j);
      for (int l = 0; l < j; ++l) v -= A(i, l) * A(j, l);
      A(i, j) = v * inv;
    }
  }
  return true;
}

/// Column J of psd_cholesky<kStates>(A, 0) (the same operations in the same order), with
/// fixed-length column segments: L(J.., J) = A(J.., J) - sum_l L(J.., l) L(J, l),
/// then the pivot test and the scaling.
template <int J>
bool psd_cholesky_column(StateMatrix& A) {
  constexpr int m = kStates - J;
  const double a_jj = A(J, J);
  auto c = A.col(J).template tail<m>();
  for (int l = 0; l < J; ++l) c -= A(J, l) * A.col(l).template tail<m>();
  const double d = c(0);
  if (!(d > 1e-14 * std::abs(a_jj))) {
    if (std::isnan(d)) return false;
    c.setZero();
    return true;
  }
  const double ljj = std::sqrt(d);  // 1 / ljj = ljj / d: square root and division side by side
  c(0) = ljj;
  c.template tail<m - 1>() *= ljj * (1.0 / d);
  return true;
}
template <int... J>
bool psd_cholesky_states(StateMatrix& A, std::integer_sequence<int, J...>) {
  return (psd_cholesky_column<J>(A) && ...);
}

/// U with U'U = M for a symmetric PSD M given by its lower triangle (overwritten): psd_cholesky
/// (no strict pivots; a flat direction gets a zero row of U), then U = L'.
inline bool psd_cholesky_upper(StateMatrix& M, StateMatrix& U) {
  if (!psd_cholesky_states(M, std::make_integer_sequence<int, kStates>{})) return false;
  U = M.transpose().triangularView<Eigen::Upper>();
  return true;
}

/// y += P x with P = U'U.
inline void gram_mul_add(const StateMatrix& U, const StateVector& x, StateVector& y) {
  StateVector ux;
  ux.noalias() = U.lazyProduct(x);
  y.noalias() += U.transpose().lazyProduct(ux);
}

// Products with upper triangular factors, unrolled at compile time over the column index so
// that every column segment has a fixed length (column l of an upper triangular matrix has
// l + 1 entries): Y' Z and the lower triangle of Y'Y for an upper triangular Y.

/// M(i, j) = Y(:, i)' Z(:, j), j < nz, for an upper triangular Y (Z dense).
template <int... I>
void upper_t_times(const StateMatrix& Y, const InputMatrix& Z, int nz,
                   Eigen::Matrix<double, kStates, kInputs>& M, std::integer_sequence<int, I...>) {
  for (int j = 0; j < nz; ++j) {
    ((M(I, j) = Y.col(I).template head<I + 1>().dot(Z.col(j).template head<I + 1>())), ...);
  }
}

/// M(i, j) += Y(:, i)' Y(:, j) for i >= j, Y upper triangular: the overlap is rows 0..j.
template <int J>
void upper_gram_column(const StateMatrix& Y, StateMatrix& M) {
  const auto yj = Y.col(J).template head<J + 1>();
  for (int i = J; i < kStates; ++i) M(i, J) += Y.col(i).template head<J + 1>().dot(yj);
}
template <int... J>
void upper_gram(const StateMatrix& Y, StateMatrix& M, std::integer_sequence<int, J...>) {
  (upper_gram_column<J>(Y, M), ...);
}

/// Lower triangle of M -= X(:, 0..nz) X(:, 0..nz)' (column J from row J down: fixed lengths).
template <int J>
void lower_rank_update_column(const Eigen::Matrix<double, kStates, kInputs>& X, int nz,
                              StateMatrix& M) {
  auto m = M.col(J).template tail<kStates - J>();
  for (int l = 0; l < nz; ++l) m -= X(J, l) * X.col(l).template tail<kStates - J>();
}
template <int... J>
void lower_rank_update(const Eigen::Matrix<double, kStates, kInputs>& X, int nz, StateMatrix& M,
                       std::integer_sequence<int, J...>) {
  (lower_rank_update_column<J>(X, nz, M), ...);
}

using StateIndices = std::make_integer_sequence<int, kStates>;

/// out = G x + D u (u may be null: no input terms) over the nonzero columns of G and D (their
/// contiguous copies Gc, Dc).
void rows_mul(const ocp::Stage& st, const StageWork& S, const StateVector& x,
              const InputVector* u, ocp::GeneralVector& out) {
  out.setZero(st.num_general());
  for (int a = 0; a < S.n_g_cols; ++a) out += x(S.g_cols[a]) * S.Gc.col(a);
  if (u == nullptr) return;
  for (int a = 0; a < S.n_d_cols; ++a) out += (*u)(S.d_cols[a]) * S.Dc.col(a);
}

/// gx += G'v and (gu non-null) gu += D'v over the nonzero columns of G and D.
void rows_tmul_add(const StageWork& S, const ocp::GeneralVector& v, StateVector& gx,
                   InputVector* gu) {
  for (int a = 0; a < S.n_g_cols; ++a) gx(S.g_cols[a]) += S.Gc.col(a).dot(v);
  if (gu == nullptr) return;
  for (int a = 0; a < S.n_d_cols; ++a) (*gu)(S.d_cols[a]) += S.Dc.col(a).dot(v);
}

/// M += G' diag(d_eff) G on the nonzero columns of G (lower triangle and diagonal only).
void add_row_weights(const StageWork& S, StateMatrix& M) {
  if (S.t.size() == 0) return;
  for (int b = 0; b < S.n_g_cols; ++b) {
    const int j = S.g_cols[b];
    for (int a = 0; a <= b; ++a) {
      const int i = S.g_cols[a];
      double v = 0.0;
      for (Eigen::Index r = 0; r < S.t.size(); ++r) v += S.Gc(r, a) * S.d_eff(r) * S.Gc(r, b);
      M(j, i) += v;
    }
  }
}

constexpr int kRefinementPasses = 3;
constexpr int kNoProgressIterations = 25;  // iterations without a better iterate -> stop

double inf_norm(const auto& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

/// Orthonormal bases of range(E') (Yb, with E' = Yb R) and of null(E) (Zb), by modified
/// Gram-Schmidt applied twice; false when E is (numerically) rank deficient.
bool equality_basis(const ocp::EqualityMatrix& E, StageWork& S) {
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

void RiccatiIpm::compare_cached(const ocp::OcpQp& qp) {
  checked_.clear();
  if (qp.horizon < 1 || static_cast<int>(qp.stages.size()) < qp.horizon + 1) return;
  const int N = qp.horizon;
  checked_.resize(static_cast<std::size_t>(N + 1));  // capacity: largest N + 1 seen
  const auto same = [](const auto& a, const auto& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
  };
  for (int k = 0; k <= N && k < static_cast<int>(stages_.size()); ++k) {
    const ocp::Stage& st = qp.stages[k];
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

void RiccatiIpm::load_data(const ocp::OcpQp& qp) {
  N_ = qp.horizon;
  if (static_cast<int>(stages_.size()) < N_ + 1) stages_.resize(N_ + 1);
  num_inequalities_ = 0;
  equality_rank_ok_ = true;
  scale_dual_ = 1.0;
  scale_primal_ = std::max(1.0, inf_norm(qp.x0));
  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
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

void RiccatiIpm::initialize(const ocp::OcpQp& qp, const ocp::OcpSolution* ws, bool allow_lqr) {
  const bool warm = ws != nullptr;
  const double floor = warm ? options_.warm_slack : options_.initial_slack;
  const double mu0 = warm ? options_.warm_mu : options_.initial_mu;
  const bool duals = warm && options_.warm_start_duals;

  // Primal: the warm start, or the unconstrained LQ optimum (one Newton step with every
  // multiplier at zero), falling back to a rollout of the smallest admissible inputs.
  stages_[0].x = qp.x0;
  for (int k = 0; k < N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    if (warm) {
      S.u = ws->u[k];
      stages_[k + 1].x = ws->x[k + 1];
    } else {
      for (int i = 0; i < kInputs; ++i) S.u(i) = std::clamp(0.0, st.u_lb(i), st.u_ub(i));
      stages_[k + 1].x = st.b;
      stages_[k + 1].x.noalias() += st.A.lazyProduct(S.x);
      stages_[k + 1].x.noalias() += st.B.lazyProduct(S.u);
    }
    if (duals) {
      S.pi = ws->pi[k];
      S.nu = ws->nu[k];
    }
  }

  if (!warm && allow_lqr && options_.cold_start_lqr) {
    for (int k = 0; k <= N_; ++k) {
      StageWork& S = stages_[k];
      S.t.setOnes();
      S.s = S.soft_mask;
      S.lam.setZero();
      S.lam_s.setZero();
      S.pi.setZero();
      S.nu.setZero();
    }
    terminal_.t = 1.0;
    terminal_.lam = 0.0;
    compute_residuals(qp);
    if (factorize(qp)) {
      solve_newton(qp, 0.0, 0);
      bool finite = true;
      for (int k = 0; k <= N_; ++k) finite = finite && stages_[k].dx.allFinite() && stages_[k].du.allFinite();
      if (finite) {
        // Keep whichever start violates the hard constraints less (LQ optimum or rollout).
        const double rollout_violation = hard_violation(qp);
        for (int k = 0; k <= N_; ++k) {
          if (k >= 1) stages_[k].x += stages_[k].dx;
          if (k < N_) stages_[k].u += stages_[k].du;
        }
        if (hard_violation(qp) > rollout_violation) {
          for (int k = 0; k <= N_; ++k) {
            if (k >= 1) stages_[k].x -= stages_[k].dx;
            if (k < N_) stages_[k].u -= stages_[k].du;
          }
        }
      }
    }
  }

  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    init_bounds(S.xl, S.x, -1.0, floor, mu0, duals ? &ws->mu_x_lb[k] : nullptr);
    init_bounds(S.xu, S.x, 1.0, floor, mu0, duals ? &ws->mu_x_ub[k] : nullptr);
    if (k < N_) {
      init_bounds(S.ul, S.u, -1.0, floor, mu0, duals ? &ws->mu_u_lb[k] : nullptr);
      init_bounds(S.uu, S.u, 1.0, floor, mu0, duals ? &ws->mu_u_ub[k] : nullptr);
    }
    const int ng = st.num_general();
    if (ng == 0) continue;
    ocp::GeneralVector c;
    rows_mul(st, S, S.x, k < N_ ? &S.u : nullptr, c);
    c -= st.g;
    for (int i = 0; i < ng; ++i) {
      if (S.soft_mask(i) > 0.0) {
        // s >= floor with t = s - c >= floor; lam + lam_s = w exactly.
        double s = std::max(c(i) + floor, floor);
        if (warm) s = std::max(s, ws->s[k](i));
        S.s(i) = s;
        S.t(i) = s - c(i);
        const double w = st.soft(i);
        double lam = std::min(mu0 / S.t(i), 0.5 * w);
        if (duals && std::isfinite(ws->mu_g[k](i))) lam = std::clamp(ws->mu_g[k](i), 0.05 * w, 0.95 * w);
        S.lam(i) = lam;
        S.lam_s(i) = w - lam;
      } else {
        S.s(i) = 0.0;
        S.lam_s(i) = 0.0;
        S.t(i) = std::max(-c(i), floor);
        S.lam(i) = mu0 / S.t(i);
        if (duals && std::isfinite(ws->mu_g[k](i))) S.lam(i) = std::max(S.lam(i), ws->mu_g[k](i));
      }
    }
  }

  if (terminal_.active) {
    const StateVector e = stages_[N_].x - qp.terminal.center;
    const double h = e.dot(qp.terminal.P * e) - qp.terminal.level;
    terminal_.t = std::max(-h, floor * std::max(qp.terminal.level, 1e-3));
    terminal_.lam = mu0 / terminal_.t;
    if (duals && std::isfinite(ws->mu_terminal)) terminal_.lam = std::max(terminal_.lam, ws->mu_terminal);
  }
}

double RiccatiIpm::hard_violation(const ocp::OcpQp& qp) const {
  double v = 0.0;
  const auto positive = [](const auto& e) { return e.cwiseMax(0.0).sum(); };
  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    const StageWork& S = stages_[k];
    v += positive(S.xu.mask.cwiseProduct(S.x - S.xu.bound)) +
         positive(S.xl.mask.cwiseProduct(S.xl.bound - S.x));
    if (k < N_) {
      v += positive(S.uu.mask.cwiseProduct(S.u - S.uu.bound)) +
           positive(S.ul.mask.cwiseProduct(S.ul.bound - S.u));
    }
    for (int i = 0; i < st.num_general(); ++i) {
      if (S.soft_mask(i) > 0.0) continue;
      double c = st.G.row(i).dot(S.x) - st.g(i);
      if (k < N_) c += st.D.row(i).dot(S.u);
      v += std::max(c, 0.0);
    }
  }
  if (terminal_.active) {
    const StateVector e = stages_[N_].x - qp.terminal.center;
    v += std::max(e.dot(qp.terminal.P * e) - qp.terminal.level, 0.0);
  }
  return v;
}

template <int n>
void RiccatiIpm::bound_pair_residuals(BoundBlock<n>& lo, BoundBlock<n>& hi,
                                      const Eigen::Matrix<double, n, 1>& z,
                                      Eigen::Matrix<double, n, 1>& grad, Norms& norms,
                                      double& comp_sum, double& lam_sum) {
  bound_residual(lo, z, -1.0);
  bound_residual(hi, z, 1.0);
  grad += hi.lam - lo.lam;
  norms.primal = std::max({norms.primal, inf_norm(lo.r), inf_norm(hi.r)});
  comp_sum += bound_complementarity_sum(lo) + bound_complementarity_sum(hi);
  lam_sum += lo.lam.sum() + hi.lam.sum();
  norms.complementarity = std::max(
      {norms.complementarity, bound_complementarity_max(lo), bound_complementarity_max(hi)});
  norms.lam_max = std::max({norms.lam_max, lo.lam.maxCoeff(), hi.lam.maxCoeff()});
}

RiccatiIpm::Norms RiccatiIpm::compute_residuals(const ocp::OcpQp& qp) {
  Norms n;
  double comp_sum = 0.0, lam_sum = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    const bool has_input = k < N_;
    if (S.q_diag) {
      S.grad_x = st.Q.diagonal().cwiseProduct(S.x);
    } else {
      S.grad_x.noalias() = st.Q.lazyProduct(S.x);
    }
    S.grad_x += st.q;
    if (k >= 1) bound_pair_residuals(S.xl, S.xu, S.x, S.grad_x, n, comp_sum, lam_sum);
    if (has_input) {
      if (S.r_diag) {
        S.grad_u = st.R.diagonal().cwiseProduct(S.u);
      } else {
        S.grad_u.noalias() = st.R.lazyProduct(S.u);
      }
      S.grad_u += st.r;
      bound_pair_residuals(S.ul, S.uu, S.u, S.grad_u, n, comp_sum, lam_sum);
    }
    const int ng = st.num_general();
    if (ng > 0) {
      rows_mul(st, S, S.x, has_input ? &S.u : nullptr, S.r_g);
      S.r_g += S.t - S.s - st.g;
      rows_tmul_add(S, S.lam, S.grad_x, has_input ? &S.grad_u : nullptr);
      S.r_w = S.soft_mask.cwiseProduct(st.soft - S.lam - S.lam_s);
      n.primal = std::max(n.primal, inf_norm(S.r_g));
      n.stationarity = std::max(n.stationarity, inf_norm(S.r_w));
      comp_sum += S.t.dot(S.lam) + S.s.dot(S.lam_s);
      lam_sum += S.lam.sum() + S.lam_s.sum();
      n.complementarity = std::max({n.complementarity, S.t.cwiseProduct(S.lam).maxCoeff(),
                                    S.s.cwiseProduct(S.lam_s).maxCoeff()});
      n.lam_max = std::max({n.lam_max, S.lam.maxCoeff(), S.lam_s.maxCoeff()});
    }
    if (k == N_ && terminal_.active) {
      const StateVector e = S.x - qp.terminal.center;
      terminal_.grad.noalias() = 2.0 * (qp.terminal.P.lazyProduct(e));
      terminal_.r = 0.5 * e.dot(terminal_.grad) - qp.terminal.level + terminal_.t;
      S.grad_x += terminal_.lam * terminal_.grad;
      n.primal = std::max(n.primal, std::abs(terminal_.r));
      comp_sum += terminal_.t * terminal_.lam;
      lam_sum += terminal_.lam;
      n.complementarity = std::max(n.complementarity, terminal_.t * terminal_.lam);
      n.lam_max = std::max(n.lam_max, terminal_.lam);
    }
    if (has_input) {
      S.r_dyn = st.b - stages_[k + 1].x;
      S.r_dyn.noalias() += st.A.lazyProduct(S.x);
      S.r_dyn.noalias() += st.B.lazyProduct(S.u);
      n.primal = std::max(n.primal, inf_norm(S.r_dyn));
      if (S.nu.size() > 0) {
        S.r_eq.noalias() = st.E.lazyProduct(S.u);
        S.r_eq -= st.e;
        n.primal = std::max(n.primal, inf_norm(S.r_eq));
      }
      n.multiplier_max = std::max(n.multiplier_max, inf_norm(S.pi));
      if (S.nu.size() > 0) n.multiplier_max = std::max(n.multiplier_max, inf_norm(S.nu));
      InputVector su = S.grad_u;
      su.noalias() += st.B.transpose().lazyProduct(S.pi);
      if (S.nu.size() > 0) su.noalias() += st.E.transpose().lazyProduct(S.nu);
      n.stationarity = std::max(n.stationarity, inf_norm(su));
    }
    if (k >= 1) {
      StateVector sx = S.grad_x - stages_[k - 1].pi;
      if (has_input) sx.noalias() += st.A.transpose().lazyProduct(S.pi);
      n.stationarity = std::max(n.stationarity, inf_norm(sx));
    }
  }
  n.mu = num_inequalities_ > 0 ? comp_sum / num_inequalities_ : 0.0;
  n.lam_mean = num_inequalities_ > 0 ? lam_sum / num_inequalities_ : 0.0;
  n.multiplier_max = std::max(n.multiplier_max, n.lam_max);
  return n;
}

bool RiccatiIpm::factorize(const ocp::OcpQp& qp) {
  // Square-root Riccati recursion (as in HPIPM): with P_{k+1} = U'U (U upper triangular, the
  // transpose of the Cholesky factor), stage k's Hessian over (w, x), w = T' u the input in the
  // basis T = [null(E) range(E')], is
  //   M = [T'(R~ + B'PB)T  T'(S~ + B'PA); .  Q~ + A'PA] = RSQ + Y'Y,  Y = U [B T  A],
  // whose Cholesky factor [Lv 0; Lxv U_k'] gives P_k = U_k'U_k directly: every P_k is PSD by
  // construction, however large the barrier weights (lam / t up to 1e16) get. The inputs fixed
  // by the equality (the range(E') part of w) are taken out of M (unit pivot, no coupling) and
  // enter the vector pass as a known offset. R~, S~, Q~ are R, 0, Q plus the bounds' barrier
  // weights and the general rows' condensed weights D' d D, D' d G, G' d G.
  // All products are between small fixed-size blocks: lazyProduct evaluates them coefficient-
  // wise, where Eigen's default for sizes above 8 would pack them for its blocked GEMM kernel.
  //
  // Condensed barrier weights of the general rows (effective weight for soft rows).
  for (int k = 0; k <= N_; ++k) {
    StageWork& S = stages_[k];
    for (int i = 0; i < S.t.size(); ++i) {
      if (S.soft_mask(i) > 0.0) {
        const bool on = S.lam(i) > 0.0 && S.lam_s(i) > 0.0;  // off only for the LQR start
        S.d_eff(i) = on ? 1.0 / (S.t(i) / S.lam(i) + S.s(i) / S.lam_s(i)) : 0.0;
      } else {
        S.d_eff(i) = S.lam(i) / S.t(i);
      }
    }
  }

  // Everything of a stage's Hessian that does not depend on the cost-to-go, for every stage
  // first: the recursion below then carries only the work that has to wait for P_{k+1}.
  for (int k = 0; k < N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    const int ng = static_cast<int>(S.t.size());
    const bool eq = S.nz < kInputs;
    // R~ (Ht) and S~ (St, only when D has a nonzero column). Only the nonzero columns of D
    // and G enter the products.
    S.Ht = st.R;
    S.Ht.diagonal() += set_bound_weight(S.ul) + set_bound_weight(S.uu);
    const bool cross = S.cross = ng > 0 && S.n_d_cols > 0;
    if (cross) {
      S.DD = S.d_eff.asDiagonal() * S.Dc;
      for (int a = 0; a < S.n_d_cols; ++a) {
        const int i = S.d_cols[a];
        for (int b = 0; b < S.n_d_cols; ++b) S.Ht(i, S.d_cols[b]) += S.DD.col(a).dot(S.Dc.col(b));
      }
      S.St.setZero();
      for (int a = 0; a < S.n_d_cols; ++a) {
        const int i = S.d_cols[a];
        for (int b = 0; b < S.n_g_cols; ++b) S.St(i, S.g_cols[b]) = S.DD.col(a).dot(S.Gc.col(b));
      }
    } else {
      S.St.setZero();
    }
    if (eq) {
      const InputSquare HT = S.Ht.lazyProduct(S.T);
      S.Mww0.noalias() = S.T.transpose().lazyProduct(HT);
    } else {
      S.Mww0 = S.Ht;
    }
    // Inputs fixed by the equality: unit pivot, no coupling.
    for (int j = S.nz; j < kInputs; ++j) {
      S.Mww0.row(j).setZero();
      S.Mww0.col(j).setZero();
      S.Mww0(j, j) = 1.0;
    }
    if (k == 0) {
      set_bound_weight(S.xl);  // masked out at k = 0: zero weights
      set_bound_weight(S.xu);
      continue;
    }
    S.Qt = st.Q;
    S.Qt.diagonal() += set_bound_weight(S.xl) + set_bound_weight(S.xu);
    add_row_weights(S, S.Qt);
  }

  // Terminal stage: P_N = Q_N + barrier terms (+ 2 lam_T P + (lam_T / t_T) grad grad').
  {
    const ocp::Stage& st = qp.stages[N_];
    StageWork& SN = stages_[N_];
    StateMatrix PN = st.Q;
    PN.diagonal() += set_bound_weight(SN.xl) + set_bound_weight(SN.xu);
    set_bound_weight(SN.ul);  // no inputs at k = N: zero weights
    set_bound_weight(SN.uu);
    add_row_weights(SN, PN);
    if (terminal_.active) {
      PN += (2.0 * terminal_.lam) * qp.terminal.P;
      PN.noalias() += ((terminal_.lam / terminal_.t) * terminal_.grad) * terminal_.grad.transpose();
    }
    if (!PN.allFinite() || !psd_cholesky_upper(PN, SN.U)) return false;
  }

  for (int k = N_ - 1; k >= 0; --k) {
    StageWork& S = stages_[k];
    const StateMatrix& Un = stages_[k + 1].U;
    const int nz = S.nz;
    const bool cross = S.cross, eq = nz < kInputs;

    // Y = U_{k+1} [B T  A] = [Yw Yx] and M = RSQ + Y'Y in blocks: Mww (free inputs), Mxw,
    // Mxx. Yx = U A takes only A's nonzeros (column axpys). All other products are fixed-size
    // column dots (U is upper triangular with zeros below). At k = 0 the state blocks are not
    // needed (dx_0 = 0).
    InputMatrix Yw;
    Yw.noalias() = Un.lazyProduct(S.BT);
    InputSquare Mww = S.Mww0;
    for (int j = 0; j < nz; ++j) {
      for (int i = j; i < nz; ++i) Mww(i, j) += Yw.col(i).dot(Yw.col(j));
    }
    if (!Mww.allFinite()) return false;
    // The fixed inputs (nz..) are unit pivots without coupling: already their own factor.
    S.Lv = Mww;
    if (!psd_cholesky<kInputs>(S.Lv, kInputs, nz)) {
      // Rounding can cost a positive definite input block (condition 1e16 near convergence) its
      // last pivot: retry once with a relative shift; an indefinite R still fails.
      S.Lv = Mww;
      S.Lv.diagonal().array() += 1e-12 * Mww.diagonal().cwiseAbs().maxCoeff();
      if (!psd_cholesky<kInputs>(S.Lv, kInputs)) return false;
    }
    // Lvi = Lv^-1 (lower triangular, column by column; the fixed inputs' block is the identity).
    S.Lvi.setZero();
    for (int j = 0; j < kInputs; ++j) S.Lvi(j, j) = 1.0 / S.Lv(j, j);  // independent divisions
    for (int j = 0; j < nz; ++j) {
      for (int i = j + 1; i < nz; ++i) {
        double v = 0.0;
        for (int l = j; l < i; ++l) v += S.Lv(i, l) * S.Lvi(l, j);
        S.Lvi(i, j) = -v * S.Lvi(i, i);
      }
    }
    if (k == 0) continue;

    const SparseStateMatrix& A = S.As;
    StateMatrix Yx;
    for (int j = 0; j < kStates; ++j) {
      auto y = Yx.col(j);
      y.setZero();
      for (int p = A.start[j]; p < A.start[j + 1]; ++p) y += A.val[p] * Un.col(A.row[p]);
    }
    // Mxw = Yx'Yw + S~'T (the fixed inputs' columns are 0), then Lxv = Mxw Lv^-T.
    // With an upper triangular A, Yx = U A is upper triangular too.
    Eigen::Matrix<double, kStates, kInputs> Mxw;
    if (A.upper) {
      upper_t_times(Yx, Yw, nz, Mxw, StateIndices{});
    } else {
      for (int j = 0; j < nz; ++j) {
        for (int i = 0; i < kStates; ++i) Mxw(i, j) = Yx.col(i).dot(Yw.col(j));
      }
    }
    for (int j = nz; j < kInputs; ++j) Mxw.col(j).setZero();
    if (cross) {
      for (int j = 0; j < nz; ++j) {
        for (int i = 0; i < kStates; ++i) Mxw(i, j) += eq ? S.St.col(i).dot(S.T.col(j)) : S.St(j, i);
      }
    }
    S.Lxv.noalias() = Mxw.lazyProduct(S.Lvi.transpose());
    // The Schur complement P_k = Q~ + Yx'Yx - Lxv Lxv' (upper triangle), then P_k = U_k'U_k.
    StateMatrix& Mxx = S.Qt;  // Q~ is not read again: the Schur complement is formed in place
    lower_rank_update(S.Lxv, nz, Mxx, StateIndices{});
    if (A.upper) {
      upper_gram(Yx, Mxx, StateIndices{});
    } else {
      for (int j = 0; j < kStates; ++j) {
        for (int i = j; i < kStates; ++i) Mxx(i, j) += Yx.col(i).dot(Yx.col(j));
      }
    }
    // An Inf or NaN anywhere in Mxx shows on its diagonal (a Gram or rank update puts every
    // entry's square there); the factorisation itself fails on a NaN pivot.
    if (!Mxx.diagonal().allFinite() || !psd_cholesky_upper(Mxx, S.U)) return false;
  }
  return true;
}

void RiccatiIpm::build_rhs(const ocp::OcpQp& qp, double sigma_mu) {
  // Right-hand sides of the condensed system: the stage gradients q_hat, r_hat (with the
  // barrier terms folded in) and the dynamics and equality residuals.
  for (int k = 0; k <= N_; ++k) {
    StageWork& S = stages_[k];
    bound_beta(S.xl, sigma_mu);
    bound_beta(S.xu, sigma_mu);
    bound_beta(S.ul, sigma_mu);
    bound_beta(S.uu, sigma_mu);
    const int ng = static_cast<int>(S.t.size());
    for (int i = 0; i < ng; ++i) {
      const double rc = S.lam(i) * S.t(i) + S.corr(i) - sigma_mu;
      S.beta_g(i) = (S.lam(i) * S.r_g(i) - rc) / S.t(i);
      if (S.soft_mask(i) > 0.0) {
        const double dg = S.lam(i) / S.t(i), dsv = S.lam_s(i) / S.s(i);
        S.beta_s(i) = -(S.lam_s(i) * S.s(i) + S.corr_s(i) - sigma_mu) / S.s(i);
        S.beta_eff(i) = S.d_eff(i) > 0.0
                            ? (S.beta_g(i) * dsv - dg * (S.beta_s(i) - S.r_w(i))) / (dg + dsv)
                            : 0.0;
      } else {
        S.beta_s(i) = 0.0;
        S.beta_eff(i) = S.beta_g(i);
      }
    }
    S.rhs_x = S.grad_x + S.xu.beta - S.xl.beta;
    if (k < N_) {
      S.rhs_u = S.grad_u + S.uu.beta - S.ul.beta;
      S.rhs_dyn = S.r_dyn;
      S.rhs_eq = S.r_eq;
    }
    if (ng > 0) rows_tmul_add(S, S.beta_eff, S.rhs_x, k < N_ ? &S.rhs_u : nullptr);
  }
  if (terminal_.active) {
    const double rc = terminal_.lam * terminal_.t + terminal_.corr - sigma_mu;
    terminal_.beta = (terminal_.lam * terminal_.r - rc) / terminal_.t;
    stages_[N_].rhs_x += terminal_.beta * terminal_.grad;
  }
}

void RiccatiIpm::apply_hessian(const ocp::OcpQp& qp, int k, StateVector& hx,
                               InputVector& hu) const {
  const ocp::Stage& st = qp.stages[k];
  const StageWork& S = stages_[k];
  if (S.q_diag) {
    hx = st.Q.diagonal().cwiseProduct(S.dx);
  } else {
    hx.noalias() = st.Q.lazyProduct(S.dx);
  }
  hx += (S.xl.w + S.xu.w).cwiseProduct(S.dx);
  const int ng = static_cast<int>(S.t.size());
  if (k < N_) {
    if (S.r_diag) {
      hu = st.R.diagonal().cwiseProduct(S.du);
    } else {
      hu.noalias() = st.R.lazyProduct(S.du);
    }
    hu += (S.ul.w + S.uu.w).cwiseProduct(S.du);
  } else {
    hu.setZero();
  }
  if (ng > 0) {
    ocp::GeneralVector adz;
    rows_mul(st, S, S.dx, k < N_ ? &S.du : nullptr, adz);
    adz = adz.cwiseProduct(S.d_eff);
    rows_tmul_add(S, adz, hx, k < N_ ? &hu : nullptr);
  }
  if (k == N_ && terminal_.active) {
    hx.noalias() += (2.0 * terminal_.lam) * (qp.terminal.P.lazyProduct(S.dx));
    hx += (terminal_.lam / terminal_.t * terminal_.grad.dot(S.dx)) * terminal_.grad;
  }
}

void RiccatiIpm::riccati_solve(const ocp::OcpQp& qp, bool with_nu) {
  // Backward vector pass with the square-root factors of factorize(). The inputs fixed by the
  // equality, du_p = Yb R^-T (-rhs_eq), enter as an offset of the dynamics and the gradients.
  stages_[N_].p = stages_[N_].rhs_x;
  for (int k = N_ - 1; k >= 0; --k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    const StageWork& Sn = stages_[k + 1];
    const bool eq = S.nz < kInputs;
    StateVector c = S.rhs_dyn;
    if (eq) {
      S.du_p.setZero();
      for (Eigen::Index c = 0; c < S.rhs_eq.size(); ++c) S.du_p += S.rhs_eq(c) * S.Pe.col(c);
      c.noalias() += st.B.lazyProduct(S.du_p);
    }
    // vbar = p_{k+1} + P_{k+1} c, P = U'U.
    StateVector vbar = Sn.p;
    gram_mul_add(Sn.U, c, vbar);
    InputVector gu = S.rhs_u;
    gu.noalias() += st.B.transpose().lazyProduct(vbar);
    if (eq) gu.noalias() += S.Ht.lazyProduct(S.du_p);
    InputVector gw;
    if (eq) {
      gw.noalias() = S.T.transpose().lazyProduct(gu);
      gw.tail(kInputs - S.nz).setZero();
    } else {
      gw = gu;
    }
    S.lw.noalias() = S.Lvi.lazyProduct(gw);
    if (k >= 1) {
      S.p = S.rhs_x;
      S.p.noalias() += st.A.transpose().lazyProduct(vbar);
      if (eq && S.cross) S.p.noalias() += S.St.transpose().lazyProduct(S.du_p);
      S.p.noalias() -= S.Lxv.lazyProduct(S.lw);
    }
  }
  // Forward pass: dx_0 = 0 (x_0 = x0 always holds); pi_k = P_{k+1} dx_{k+1} + p_{k+1}.
  stages_[0].dx.setZero();
  for (int k = 0; k < N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    StageWork& Sn = stages_[k + 1];
    const bool eq = S.nz < kInputs;
    InputVector rw = S.lw;
    if (k >= 1) rw.noalias() += S.Lxv.transpose().lazyProduct(S.dx);
    // dw = -Lv^-T rw (the fixed inputs' entries come out 0).
    InputVector dw;
    dw.noalias() = -(S.Lvi.transpose().lazyProduct(rw));
    if (eq) {
      S.du = S.du_p;
      S.du.noalias() += S.T.lazyProduct(dw);
    } else {
      S.du = dw;
    }
    Sn.dx = S.rhs_dyn;
    Sn.dx.noalias() += st.A.lazyProduct(S.dx);
    Sn.dx.noalias() += st.B.lazyProduct(S.du);
    S.pi_lin = Sn.p;
    gram_mul_add(Sn.U, Sn.dx, S.pi_lin);
  }
  stages_[N_].du.setZero();
  if (with_nu) compute_nu(qp);
}

void RiccatiIpm::compute_nu(const ocp::OcpQp& qp) {
  // nu from the stage's u-stationarity (least squares on range(E')).
  for (int k = 0; k < N_; ++k) {
    StageWork& S = stages_[k];
    if (S.nu.size() == 0) continue;
    InputVector hu;
    if (S.cross) {
      StateVector hx;
      apply_hessian(qp, k, hx, hu);
    } else {
      hu.noalias() = S.Ht.lazyProduct(S.du);  // without D the u-block of the Hessian is R~
    }
    hu += S.rhs_u;
    hu.noalias() += qp.stages[k].B.transpose().lazyProduct(S.pi_lin);
    const InputVector nu = S.Nu.lazyProduct(hu);
    S.nu_lin = nu.head(S.nu_lin.size());
  }
}

double RiccatiIpm::condensed_residual(const ocp::OcpQp& qp) {
  // In place: rhs := rhs + K z for the current solution z = (dx, du, pi_lin, nu_lin).
  double res = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    StateVector hx;
    InputVector hu;
    apply_hessian(qp, k, hx, hu);
    if (k >= 1) {
      S.rhs_x += hx - stages_[k - 1].pi_lin;
      if (k < N_) S.rhs_x.noalias() += st.A.transpose().lazyProduct(S.pi_lin);
      res = std::max(res, inf_norm(S.rhs_x));
    }
    if (k < N_) {
      S.rhs_u += hu;
      S.rhs_u.noalias() += st.B.transpose().lazyProduct(S.pi_lin);
      if (S.nu.size() > 0) {
        S.rhs_u.noalias() += st.E.transpose().lazyProduct(S.nu_lin);
        S.rhs_eq.noalias() += st.E.lazyProduct(S.du);
        res = std::max(res, inf_norm(S.rhs_eq));
      }
      S.rhs_dyn.noalias() += st.A.lazyProduct(S.dx);
      S.rhs_dyn.noalias() += st.B.lazyProduct(S.du);
      S.rhs_dyn -= stages_[k + 1].dx;
      res = std::max({res, inf_norm(S.rhs_u), inf_norm(S.rhs_dyn)});
    }
  }
  return res;
}

void RiccatiIpm::recover_inequalities(const ocp::OcpQp& qp) {
  // The largest step to the boundary is taken stage by stage while the directions are at hand.
  double alpha = 1e300;
  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    bound_recover(S.xl, S.dx, -1.0);
    bound_recover(S.xu, S.dx, 1.0);
    bound_recover(S.ul, S.du, -1.0);
    bound_recover(S.uu, S.du, 1.0);
    const int ng = static_cast<int>(S.t.size());
    if (ng == 0) {
      alpha = stage_max_step(S, alpha);
      continue;
    }
    ocp::GeneralVector adz;
    rows_mul(st, S, S.dx, k < N_ ? &S.du : nullptr, adz);
    for (int i = 0; i < ng; ++i) {
      const double dg = S.lam(i) / S.t(i);
      if (S.soft_mask(i) > 0.0) {
        const double dsv = S.lam_s(i) / S.s(i);
        S.ds(i) = S.d_eff(i) > 0.0
                      ? (dg * adz(i) + S.beta_g(i) + S.beta_s(i) - S.r_w(i)) / (dg + dsv)
                      : 0.0;
        S.dt(i) = -S.r_g(i) - adz(i) + S.ds(i);
        S.dlam(i) = dg * (adz(i) - S.ds(i)) + S.beta_g(i);
        S.dlam_s(i) = S.r_w(i) - S.dlam(i);  // keeps w - lam - lam_s linear-exact
      } else {
        S.ds(i) = 0.0;
        S.dlam_s(i) = 0.0;
        S.dt(i) = -S.r_g(i) - adz(i);
        S.dlam(i) = dg * adz(i) + S.beta_g(i);
      }
    }
    alpha = stage_max_step(S, alpha);
  }
  if (terminal_.active) {
    const double adz = terminal_.grad.dot(stages_[N_].dx);
    terminal_.dt = -terminal_.r - adz;
    terminal_.dlam = terminal_.lam / terminal_.t * adz + terminal_.beta;
    if (terminal_.dt < 0.0) alpha = std::min(alpha, -terminal_.t / terminal_.dt);
    if (terminal_.dlam < 0.0) alpha = std::min(alpha, -terminal_.lam / terminal_.dlam);
  }
  max_step_ = alpha;
}

void RiccatiIpm::solve_newton(const ocp::OcpQp& qp, double sigma_mu, int refinement_passes) {
  build_rhs(qp, sigma_mu);
  // The predictor (no refinement) only needs the primal direction and the inequality
  // multipliers for its step length: nu_lin is left out there.
  const bool with_nu = refinement_passes > 0;
  riccati_solve(qp, with_nu);
  if (refinement_passes > 0) refine(qp, refinement_passes);
  recover_inequalities(qp);
}

void RiccatiIpm::refine(const ocp::OcpQp& qp, int refinement_passes) {
  // Iterative refinement on the condensed system (the Riccati solve is linear in its
  // right-hand side): near convergence lam / t reaches 1e10 and one pass leaves residuals of
  // eps * cond; each pass solves K dz = -residual with the same factors and adds dz.
  const double target = 1e-2 * settings_.tolerance * scale_iter_;
  double res = condensed_residual(qp);
  if (res > target) {
    for (int k = 0; k <= N_; ++k) {
      StageWork& S = stages_[k];
      S.acc_dx = S.dx;
      S.acc_du = S.du;
      S.acc_pi = S.pi_lin;
      S.acc_nu = S.nu_lin;
    }
    for (int pass = 0; pass < refinement_passes && res > target; ++pass) {
      riccati_solve(qp, true);
      for (int k = 0; k <= N_; ++k) {
        StageWork& S = stages_[k];
        S.acc_dx += S.dx;
        S.acc_du += S.du;
        S.acc_pi += S.pi_lin;
        S.acc_nu += S.nu_lin;
      }
      res = condensed_residual(qp);
    }
    for (int k = 0; k <= N_; ++k) {
      StageWork& S = stages_[k];
      S.dx = S.acc_dx;
      S.du = S.acc_du;
      S.pi_lin = S.acc_pi;
      S.nu_lin = S.acc_nu;
    }
  }
}

double RiccatiIpm::stage_max_step(const StageWork& S, double alpha) {
  alpha = bound_step(S.xl, alpha);
  alpha = bound_step(S.xu, alpha);
  alpha = bound_step(S.ul, alpha);
  alpha = bound_step(S.uu, alpha);
  alpha = step_to_boundary(S.t, S.dt, alpha);
  alpha = step_to_boundary(S.lam, S.dlam, alpha);
  alpha = step_to_boundary(S.s, S.ds, alpha);  // hard rows: s = ds = 0
  return step_to_boundary(S.lam_s, S.dlam_s, alpha);
}

/// One bound block's share of preview_step: the products (t + alpha dt)(lam + alpha dlam) summed
/// (masked, grouped as before the merge) and their largest, and the multipliers after the step.
template <int n>
double bound_preview(const BoundBlock<n>& blk, double alpha, RiccatiIpm::StepPreview& p,
                     double& lam_sum) {
  const Eigen::Matrix<double, n, 1> lam = blk.lam + alpha * blk.dlam;
  const Eigen::Matrix<double, n, 1> prod = blk.mask.cwiseProduct((blk.t + alpha * blk.dt).cwiseProduct(lam));
  p.complementarity = std::max(p.complementarity, prod.maxCoeff());
  lam_sum += lam.sum();
  p.lam_max = std::max(p.lam_max, lam.maxCoeff());
  return prod.sum();
}

RiccatiIpm::StepPreview RiccatiIpm::preview_step(double alpha) const {
  StepPreview p;
  double sum = 0.0, lam_sum = 0.0;
  const auto rows = [&](const ocp::GeneralVector& t, const ocp::GeneralVector& dt,
                        const ocp::GeneralVector& lam, const ocp::GeneralVector& dlam) {
    const ocp::GeneralVector t1 = t + alpha * dt, lam1 = lam + alpha * dlam;
    sum += t1.dot(lam1);
    if (t.size() == 0) return;
    p.complementarity = std::max(p.complementarity, t1.cwiseProduct(lam1).maxCoeff());
    lam_sum += lam1.sum();
    p.lam_max = std::max(p.lam_max, lam1.maxCoeff());
  };
  for (int k = 0; k <= N_; ++k) {
    const StageWork& S = stages_[k];
    const double xl = bound_preview(S.xl, alpha, p, lam_sum);
    const double xu = bound_preview(S.xu, alpha, p, lam_sum);
    const double ul = bound_preview(S.ul, alpha, p, lam_sum);
    const double uu = bound_preview(S.uu, alpha, p, lam_sum);
    sum += xl + xu + ul + uu;
    rows(S.t, S.dt, S.lam, S.dlam);
    rows(S.s, S.ds, S.lam_s, S.dlam_s);
  }
  if (terminal_.active) {
    const double lam = terminal_.lam + alpha * terminal_.dlam;
    const double prod = (terminal_.t + alpha * terminal_.dt) * lam;
    sum += prod;
    p.complementarity = std::max(p.complementarity, prod);
    lam_sum += lam;
    p.lam_max = std::max(p.lam_max, lam);
  }
  p.mu = num_inequalities_ > 0 ? sum / num_inequalities_ : 0.0;
  p.lam_mean = num_inequalities_ > 0 ? lam_sum / num_inequalities_ : 0.0;
  return p;
}

void RiccatiIpm::store_corrector_terms() {
  for (int k = 0; k <= N_; ++k) {
    StageWork& S = stages_[k];
    bound_store_corrector(S.xl);
    bound_store_corrector(S.xu);
    bound_store_corrector(S.ul);
    bound_store_corrector(S.uu);
    S.corr = S.dt.cwiseProduct(S.dlam);
    S.corr_s = S.ds.cwiseProduct(S.dlam_s);
  }
  terminal_.corr = terminal_.dt * terminal_.dlam;
}

void RiccatiIpm::take_step(double alpha, double* pi_nu_max) {
  for (int k = 0; k <= N_; ++k) {
    StageWork& S = stages_[k];
    if (k >= 1) S.x += alpha * S.dx;
    if (k < N_) {
      S.u += alpha * S.du;
      S.pi += alpha * (S.pi_lin - S.pi);
      if (S.nu.size() > 0) S.nu += alpha * (S.nu_lin - S.nu);
      if (pi_nu_max != nullptr) {
        *pi_nu_max = std::max(*pi_nu_max, inf_norm(S.pi));
        if (S.nu.size() > 0) *pi_nu_max = std::max(*pi_nu_max, inf_norm(S.nu));
      }
    }
    bound_step_take(S.xl, alpha);
    bound_step_take(S.xu, alpha);
    bound_step_take(S.ul, alpha);
    bound_step_take(S.uu, alpha);
    S.t += alpha * S.dt;
    S.lam += alpha * S.dlam;
    S.s += alpha * S.ds;
    S.lam_s += alpha * S.dlam_s;
    // Reset the second-order terms for the next predictor.
    S.xl.corr.setZero();
    S.xu.corr.setZero();
    S.ul.corr.setZero();
    S.uu.corr.setZero();
    S.corr.setZero();
    S.corr_s.setZero();
  }
  terminal_.t += alpha * terminal_.dt;
  terminal_.lam += alpha * terminal_.dlam;
  terminal_.corr = 0.0;
}

void RiccatiIpm::write_solution(const ocp::OcpQp& qp, ocp::OcpSolution& sol) const {
  // Every field is assigned below; resize_like only when the outer sizes differ.
  const auto n1 = static_cast<std::size_t>(N_ + 1), n0 = static_cast<std::size_t>(N_);
  if (sol.x.size() != n1 || sol.u.size() != n0 || sol.s.size() != n1 || sol.pi.size() != n0 ||
      sol.mu_x_lb.size() != n1 || sol.mu_x_ub.size() != n1 || sol.mu_u_lb.size() != n0 ||
      sol.mu_u_ub.size() != n0 || sol.mu_g.size() != n1 || sol.mu_s.size() != n1 ||
      sol.nu.size() != n0) {
    sol.resize_like(qp);
  }
  for (int k = 0; k <= N_; ++k) {
    const ocp::Stage& st = qp.stages[k];
    const StageWork& S = stages_[k];
    sol.x[k] = S.x;
    sol.s[k] = S.s.cwiseProduct(S.soft_mask);
    sol.mu_g[k] = S.lam;
    sol.mu_s[k] = S.lam_s.cwiseProduct(S.soft_mask);
    if (k >= 1) {
      sol.mu_x_lb[k] = S.xl.lam.cwiseProduct(S.xl.mask);
      sol.mu_x_ub[k] = S.xu.lam.cwiseProduct(S.xu.mask);
    } else {
      sol.mu_x_lb[k].setZero();
      sol.mu_x_ub[k].setZero();
    }
    if (k < N_) {
      sol.u[k] = S.u;
      sol.pi[k] = S.pi;
      sol.mu_u_lb[k] = S.ul.lam.cwiseProduct(S.ul.mask);
      sol.mu_u_ub[k] = S.uu.lam.cwiseProduct(S.uu.mask);
      sol.nu[k] = S.nu;
    }
    (void)st;
  }
  // Stationarity at x_0 defines lam0 (multiplier of x0 - x_0).
  StateVector lam0 = stages_[0].grad_x;
  if (N_ > 0) lam0.noalias() += qp.stages[0].A.transpose().lazyProduct(stages_[0].pi);
  sol.lam0 = lam0;
  sol.mu_terminal = terminal_.active ? terminal_.lam : 0.0;
}

SolveResult RiccatiIpm::solve(const ocp::OcpQp& qp, const ocp::OcpSolution* warm_start,
                              ocp::OcpSolution& solution) {
  const auto t_start = std::chrono::steady_clock::now();
  SolveResult result;
  // The best iterate so far is written to `solution` only when the loop is about to leave it
  // (or returns): pending_best says the current iterate is the best and not yet written. A
  // one-step solve then writes its answer once.
  bool pending_best = false;
  const auto flush_best = [&] {
    if (pending_best) write_solution(qp, solution);
    pending_best = false;
  };
  // known: the KKT residuals of `solution` when they have just been computed.
  const auto finish = [&](SolveStatus status, const char* detail,
                          const ocp::KktResiduals* known = nullptr) {
    flush_best();
    result.status = status;
    result.detail = detail;
    result.residuals = known != nullptr ? *known : ocp::kkt_residuals(qp, solution);
    result.objective = ocp::objective(qp, solution);
    result.solve_time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start)
            .count();
    return result;
  };

  // Stages whose Q, R (A, B, E) are bitwise the cached ones were validated with them: validate
  // skips their finiteness and symmetry checks and load_data their analysis.
  compare_cached(qp);
  const std::string problem = ocp::validate(qp, checked_);
  if (!problem.empty()) {
    result.status = SolveStatus::kInvalidProblem;
    result.detail = problem;
    if (qp.horizon >= 0 && static_cast<int>(qp.stages.size()) >= qp.horizon + 1) {
      solution.resize_like(qp);
    }
    result.solve_time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start)
            .count();
    return result;
  }

  load_data(qp);
  if (!equality_rank_ok_) {
    // No factorisation with a rank-deficient E (its null-space basis is incomplete): the
    // reported iterate is the rollout of the smallest admissible inputs.
    initialize(qp, nullptr, /*allow_lqr=*/false);
    compute_residuals(qp);
    write_solution(qp, solution);
    return finish(SolveStatus::kNumericalError, "E rank-deficient");
  }
  const bool use_warm =
      settings_.warm_start && warm_start != nullptr && warm_start_matches(qp, *warm_start);
  initialize(qp, use_warm ? warm_start : nullptr, /*allow_lqr=*/true);
  // A hard row at k = 0 without input terms only tests the fixed x0.
  {
    const ocp::Stage& st = qp.stages[0];
    for (int i = 0; i < st.num_general(); ++i) {
      if (st.soft(i) > 0.0 || !st.D.row(i).isZero()) continue;
      if (st.G.row(i).dot(qp.x0) - st.g(i) > settings_.tolerance * scale_primal_) {
        compute_residuals(qp);
        write_solution(qp, solution);
        return finish(SolveStatus::kInfeasible, "x0 violates a row");
      }
    }
  }

  const double tol = settings_.tolerance;
  // The convergence test, on the solver's own residuals and on the KKT check of a written
  // solution alike (scale_iter_ and scale_comp from the multipliers of the iterate tested).
  const auto within_tolerance = [&](double stationarity, double primal, double complementarity,
                                    double scale_comp) {
    return stationarity <= tol * scale_iter_ && primal <= tol * scale_primal_ &&
           complementarity <= tol * scale_comp;
  };
  const double divergence = options_.divergence_threshold * (1.0 + scale_dual_);
  int stalled = 0, best_iteration = -1;
  double best_merit = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    result.iterations = it;
    const Norms n = compute_residuals(qp);
    if (!std::isfinite(n.stationarity + n.primal + n.complementarity + n.lam_max)) {
      if (best_iteration < 0) write_solution(qp, solution);
      return finish(SolveStatus::kNumericalError, "NaN in iterate");
    }
    // Dual residuals are relative to the cost gradients and the multipliers (as in Ipopt's
    // s_d and the test library's residual_scale): their rounding floor scales with them.
    // Complementarity is relative to the mean multiplier (Ipopt's s_c): it bounds the slack of
    // weakly active constraints, which one large multiplier elsewhere must not loosen.
    scale_iter_ = std::max(scale_dual_, n.multiplier_max);
    const double scale_comp = std::max(scale_dual_, n.lam_mean);
    if (within_tolerance(n.stationarity, n.primal, n.complementarity, scale_comp)) {
      write_solution(qp, solution);
      return finish(SolveStatus::kSolved, "converged");
    }
    if (n.lam_max > divergence && n.primal > tol * scale_primal_) {
      write_solution(qp, solution);
      return finish(SolveStatus::kInfeasible, "dual diverged");
    }
    // Keep the best iterate (largest residual relative to its tolerance): when the barrier
    // weights outgrow double precision the iterates can get worse, and any non-solved exit
    // below returns the best one seen.
    const double merit = std::max({n.stationarity / (tol * scale_iter_),
                                   n.primal / (tol * scale_primal_),
                                   n.complementarity / (tol * scale_comp)});
    if (merit < best_merit) {
      best_merit = merit;
      best_iteration = it;
      pending_best = true;
    }
    if (it >= settings_.max_iterations) {
      return finish(SolveStatus::kIterationLimit, "max iterations");
    }
    if (it - best_iteration >= kNoProgressIterations) {
      return finish(SolveStatus::kIterationLimit, "no progress");
    }
    if (!factorize(qp)) {
      return finish(SolveStatus::kNumericalError, "not pos. def.");
    }
    if (num_inequalities_ == 0) {
      solve_newton(qp, 0.0, kRefinementPasses);
      flush_best();
      take_step(1.0);
      continue;
    }
    // Mehrotra predictor (affine scaling, sigma = 0) ...
    solve_newton(qp, 0.0, 0);
    // The affine step alone is enough when it already lands within the tolerance: the QP's
    // residuals are linear, so after a step alpha they are (1 - alpha) times the current ones,
    // and the complementarity products are evaluated exactly. The corrector is then skipped.
    // Its fraction to the boundary is Ipopt's tau = max(tau_min, 1 - mu): the multipliers of
    // inactive constraints reach 0 in exactly one affine step, so the boundary is about one full
    // step away and tau_min = 0.995 would leave 0.5 % of every residual (here mu ~ 1e-6). The
    // corrector keeps tau_min (the adaptive tau cost some hard QPs up to 15 more iterations).
    {
      const double tau = std::max(options_.fraction_to_boundary, 1.0 - n.mu);
      const double alpha = std::min(1.0, tau * max_step_);
      const double rest = 1.0 - alpha, margin = 0.5 * tol;
      const StepPreview after = preview_step(alpha);
      if (rest * n.primal <= margin * scale_primal_ && rest * n.stationarity <= margin * scale_iter_ &&
          after.complementarity <= margin * scale_comp) {
        // This iterate is not written: the new one replaces it as the reference below.
        pending_best = false;
        compute_nu(qp);
        double pi_nu_max = 0.0;
        take_step(alpha, &pi_nu_max);
        // The convergence test of the new iterate is the backend-independent KKT check of the
        // written solution (which the result reports anyway), with the tolerances scaled by
        // the new iterate's multipliers as in the test above: one residual pass instead of
        // two. NaN fails it (kkt_residuals keeps NaN). When it fails (rounding beyond the
        // prediction), the next iteration's own residuals decide; `solution` now holds this
        // iterate, so it becomes the best one the loop compares against.
        write_solution(qp, solution);
        const ocp::KktResiduals kkt = ocp::kkt_residuals(qp, solution);
        scale_iter_ = std::max({scale_dual_, pi_nu_max, after.lam_max});
        const double scale_comp_new = std::max(scale_dual_, after.lam_mean);
        if (kkt.dual <= tol * scale_iter_ &&
            within_tolerance(kkt.stationarity, kkt.primal, kkt.complementarity, scale_comp_new)) {
          result.iterations = it + 1;
          return finish(SolveStatus::kSolved, "converged", &kkt);
        }
        best_merit = std::numeric_limits<double>::infinity();
        continue;
      }
    }
    const double alpha_aff = std::min(1.0, max_step_);
    const double mu_aff = preview_step(alpha_aff).mu;
    const double sigma = std::clamp(std::pow(mu_aff / n.mu, 3.0), 0.0, 1.0);
    // ... and corrector with the same factorisation.
    // The centring target never goes below what the tolerance needs: a smaller mu only
    // makes the barrier weights lam / t (and the Riccati factors) worse conditioned.
    const double sigma_mu = std::max(sigma * n.mu, 0.1 * tol * scale_comp);
    store_corrector_terms();
    solve_newton(qp, sigma_mu, kRefinementPasses);
    const double alpha = std::min(1.0, options_.fraction_to_boundary * max_step_);
    flush_best();
    take_step(alpha);
    // No progress for several iterations: blocked by constraints that cannot hold.
    stalled = alpha < 1e-10 ? stalled + 1 : 0;
    if (stalled >= 3) {
      return finish(n.primal > tol * scale_primal_ ? SolveStatus::kInfeasible
                                                   : SolveStatus::kNumericalError,
                    "step stalled");
    }
  }
}

bool RiccatiIpm::warm_start_matches(const ocp::OcpQp& qp, const ocp::OcpSolution& ws) const {
  const int N = qp.horizon;
  const auto n1 = static_cast<std::size_t>(N + 1), n0 = static_cast<std::size_t>(N);
  if (ws.x.size() != n1 || ws.u.size() != n0 || ws.s.size() != n1) return false;
  if (options_.warm_start_duals &&
      (ws.pi.size() != n0 || ws.mu_x_lb.size() != n1 || ws.mu_x_ub.size() != n1 ||
       ws.mu_u_lb.size() != n0 || ws.mu_u_ub.size() != n0 || ws.mu_g.size() != n1 ||
       ws.nu.size() != n0)) {
    return false;
  }
  for (int k = 0; k <= N; ++k) {
    const int ng = qp.stages[k].num_general();
    if (ws.s[k].size() != ng || !ws.x[k].allFinite() || !ws.s[k].allFinite()) return false;
    if (k < N && !ws.u[k].allFinite()) return false;
    if (options_.warm_start_duals) {
      if (ws.mu_g[k].size() != ng) return false;
      if (k < N && ws.nu[k].size() != qp.stages[k].num_equality()) return false;
      if (k < N && !ws.pi[k].allFinite()) return false;
      if (k < N && !ws.nu[k].allFinite()) return false;
    }
  }
  return true;
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
