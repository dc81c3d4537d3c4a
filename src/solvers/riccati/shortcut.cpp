// The riccati backend's active-set shortcut: the QP solved as the equality-constrained LQ problem
// it is when no inequality is active except, possibly, the terminal ellipsoid, and verified.
//
// With every other inequality inactive the KKT conditions are those of the LQ problem whose
// terminal cost carries mu (x_N - c)'P(x_N - c), mu >= 0 the terminal multiplier. Let x_a be the
// LQ optimum's terminal state with mu = 0 and G the sensitivity of x_N to the terminal cost's
// linear term (x_N = x_a - G delta; G symmetric PSD, it depends only on A, B, Q, R, E and Q_N).
// The LQ problem with terminal Hessian Q_N + 2 mu P and linear term q_N - 2 mu P c has
//   (I + 2 mu G P)(x_N - c) = x_a - c,
// so with P = L L', M = L'G L = V diag(l) V' and z = V'L'(x_a - c) the constraint
// (x_N - c)'P(x_N - c) = level is the scalar secular equation sum_i z_i^2 / (1 + 2 mu l_i)^2 =
// level (decreasing in mu). Its root gives x_N; the whole trajectory is then the LQ optimum with
// the terminal linear term raised by delta = 2 mu P (x_N - c) (same stationarity at every stage,
// a strictly convex problem: the same solution). One cached factorisation of the LQ problem (no
// barrier terms) serves every solve whose A, B, Q, R, E, Q_N and P are bitwise those it was made
// from: two vector passes per solve. The answer is kept only when every other inequality holds
// at it and the IPM's own convergence test passes; otherwise the IPM solves the QP as before.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "solvers/riccati/ipm.hpp"

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {
namespace {

/// Slack of one bound block at z with zero multipliers; false when a finite bound is violated.
template <int n>
bool set_inactive(BoundBlock<n>& blk, const Eigen::Matrix<double, n, 1>& z, double sgn) {
  for (int i = 0; i < n; ++i) {
    blk.lam(i) = 0.0;
    if (blk.mask(i) == 0.0) {
      blk.t(i) = 1.0;
      continue;
    }
    const double slack = sgn * (blk.bound(i) - z(i));
    if (!(slack >= 0.0)) return false;
    blk.t(i) = slack;
  }
  return true;
}

/// The root mu > 0 of sum z_i^2 / (1 + 2 mu l_i)^2 = level (the sum at mu = 0 is above level),
/// by Newton's method on 1 / sqrt(sum) (nearly linear in mu) inside a bisection bracket; NaN when
/// there is none (the directions with l_i = 0 alone exceed the level).
double secular_root(const StateVector& z, const StateVector& l, double level) {
  double stuck = 0.0;
  const double lmax = l.maxCoeff();
  for (int i = 0; i < kStates; ++i) {
    if (!(l(i) > 1e-12 * lmax)) stuck += z(i) * z(i);
  }
  if (!(lmax > 0.0) || stuck >= level) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = std::numeric_limits<double>::infinity(), mu = 0.0;
  const double target = 1.0 / std::sqrt(level);
  for (int it = 0; it < 100; ++it) {
    double s2 = 0.0, ds2 = 0.0;
    for (int i = 0; i < kStates; ++i) {
      const double a = 1.0 / (1.0 + 2.0 * mu * l(i));
      const double w = z(i) * z(i) * a * a;
      s2 += w;
      ds2 -= 4.0 * l(i) * w * a;
    }
    const double phi = s2 - level;
    if (std::abs(phi) <= 1e-13 * level) return mu;
    (phi > 0.0 ? lo : hi) = mu;
    const double f = 1.0 / std::sqrt(s2) - target, df = -0.5 * ds2 / (s2 * std::sqrt(s2));
    double next = mu - f / df;
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * lo + 1.0;
    if (next == mu) return mu;
    mu = next;
  }
  return mu;
}

}  // namespace

bool RiccatiIpm::only_terminal_active(const OcpSolution& sol, double threshold) {
  const auto above = [threshold](const auto& v) {
    return v.size() > 0 && v.maxCoeff() > threshold;
  };
  for (std::size_t k = 0; k < sol.x.size(); ++k) {
    if (above(sol.mu_x_lb[k]) || above(sol.mu_x_ub[k]) || above(sol.mu_g[k])) return false;
    if (k < sol.u.size() && (above(sol.mu_u_lb[k]) || above(sol.mu_u_ub[k]))) return false;
  }
  return true;
}

bool RiccatiIpm::solve_lq_shortcut(const OcpQp& qp, OcpSolution& solution,
                                   ocp::KktResiduals& kkt) {
  // checked_: compare_cached(qp) ran before validate (RiccatiIpm::solve).
  // The factorisation (and the terminal tables) fit this QP when its A, B, Q, R, E and Q_N are
  // bitwise the last ones (compare_cached) and so are the horizon and the ellipsoid's P.
  bool same = lq_valid_ && qp.horizon == lq_N_ && qp.terminal.active == lq_terminal_ &&
              static_cast<int>(checked_.size()) == qp.horizon + 1;
  for (int k = 0; same && k <= qp.horizon; ++k) {
    const std::uint8_t all = k < qp.horizon ? (ocp::kCheckedWeights | ocp::kCheckedDynamics)
                                            : ocp::kCheckedWeights;
    same = (checked_[k] & all) == all;
  }
  if (same && qp.terminal.active) {
    same = std::memcmp(qp.terminal.P.data(), lq_P_.data(), sizeof(double) * kStates * kStates) == 0;
  }
  load_data(qp);  // the iterate at zero: every multiplier 0, bound slacks 1
  if (!equality_rank_ok_ || N_ < 1) return false;
  for (int k = 0; k <= N_; ++k) {
    stages_[k].t.setOnes();  // no row weights: lam / t = 0 (factorize, apply_hessian)
    stages_[k].d_eff.setZero();
  }
  stages_[0].x = qp.x0;

  if (!same) {
    lq_valid_ = false;
    if (!factorize(qp)) return false;
    if (qp.terminal.active) {
      // G column by column: the vector pass with a unit terminal gradient and nothing else.
      for (int k = 0; k <= N_; ++k) {
        StageWork& S = stages_[k];
        S.rhs_x.setZero();
        if (k < N_) {
          S.rhs_u.setZero();
          S.rhs_dyn.setZero();
          S.rhs_eq.setZero();
        }
      }
      StateMatrix G;
      for (int j = 0; j < kStates; ++j) {
        stages_[N_].rhs_x = StateVector::Unit(j);
        riccati_solve(qp, false);
        G.col(j) = -stages_[N_].dx;
      }
      const Eigen::LLT<StateMatrix> llt(qp.terminal.P);
      if (llt.info() != Eigen::Success) return false;
      lq_L_ = llt.matrixL();
      const StateMatrix LG = lq_L_.transpose().lazyProduct(G);
      StateMatrix M = LG.lazyProduct(lq_L_);
      M = 0.5 * (M + M.transpose()).eval();
      const Eigen::SelfAdjointEigenSolver<StateMatrix> eig(M);
      if (eig.info() != Eigen::Success) return false;
      lq_V_ = eig.eigenvectors();
      lq_l_ = eig.eigenvalues().cwiseMax(0.0);
      if (!lq_V_.allFinite() || !lq_l_.allFinite()) return false;
      lq_P_ = qp.terminal.P;
    }
    lq_valid_ = true;
    lq_N_ = N_;
    lq_terminal_ = qp.terminal.active;
  }

  // The LQ optimum: one Newton step from the iterate x_k = 0, u_k = 0 (x_0 = x0), every
  // multiplier 0 (the problem is quadratic). Its right-hand side is the data's linear terms.
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    S.rhs_x = st.q;  // not read at k = 0 (dx_0 = 0)
    if (k == N_) break;
    S.rhs_u = st.r;
    S.rhs_dyn = st.b;
    S.rhs_eq = -st.e;
  }
  stages_[0].rhs_dyn.noalias() += qp.stages[0].A.lazyProduct(qp.x0);
  riccati_solve(qp, false);
  double mu = 0.0;
  const StateVector e_a = stages_[N_].x + stages_[N_].dx - qp.terminal.center;
  if (qp.terminal.active && e_a.dot(qp.terminal.P.lazyProduct(e_a)) > qp.terminal.level) {
    const StateVector Le = lq_L_.transpose().lazyProduct(e_a);
    const StateVector z = lq_V_.transpose().lazyProduct(Le);
    mu = secular_root(z, lq_l_, qp.terminal.level);
    if (!std::isfinite(mu)) return false;
    const StateVector w = (z.array() / (1.0 + 2.0 * mu * lq_l_.array())).matrix();
    const StateVector y = lq_V_.lazyProduct(w);
    const StateVector e = lq_L_.transpose().triangularView<Eigen::Upper>().solve(y);
    stages_[N_].rhs_x.noalias() += (2.0 * mu) * qp.terminal.P.lazyProduct(e);
    riccati_solve(qp, true);  // the whole trajectory with mu, nu included
  } else {
    compute_nu(qp);  // x_N inside the set (or none): the LQ optimum is the answer
  }

  // The iterate: the LQ optimum, every inequality but the terminal one inactive (it must hold).
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
    StageWork& S = stages_[k];
    if (k >= 1) S.x += S.dx;
    if (k < N_) {
      S.u += S.du;
      S.pi = S.pi_lin;
      S.nu = S.nu_lin;
    }
    if (!S.x.allFinite() || !S.u.allFinite()) return false;
    if (k >= 1 && !(set_inactive(S.xl, S.x, -1.0) && set_inactive(S.xu, S.x, 1.0))) return false;
    if (k < N_ && !(set_inactive(S.ul, S.u, -1.0) && set_inactive(S.uu, S.u, 1.0))) return false;
    const int ng = st.num_general();
    if (ng == 0) continue;
    ocp::GeneralVector c;
    rows_mul(st, S, S.x, k < N_ ? &S.u : nullptr, c);
    for (int i = 0; i < ng; ++i) {
      const double slack = st.g(i) - c(i);
      if (!(slack >= 0.0)) return false;
      S.t(i) = slack;
      S.lam(i) = 0.0;
      S.s(i) = 0.0;
      S.lam_s(i) = S.soft_mask(i) > 0.0 ? st.soft(i) : 0.0;
    }
  }
  if (qp.terminal.active) {
    const StateVector e = stages_[N_].x - qp.terminal.center;
    terminal_.lam = mu;
    terminal_.t = std::max(qp.terminal.level - e.dot(qp.terminal.P.lazyProduct(e)), 0.0);
  }

  // The convergence test of the IPM's affine-step exit: the backend-independent KKT check of
  // the written solution (which the result reports), with the tolerances scaled by this
  // iterate's multipliers (the soft rows' lam_s = w and mu enter the mean).
  const Stage& st0 = qp.stages[0];
  StageWork& S0 = stages_[0];
  S0.grad_x = st0.Q.lazyProduct(qp.x0) + st0.q;  // write_solution's lam0: stage 0's multipliers are 0
  write_solution(qp, solution);
  kkt = ocp::kkt_residuals(qp, solution);
  double multiplier_max = mu, lam_sum = mu;
  for (int k = 0; k <= N_; ++k) {
    const StageWork& S = stages_[k];
    if (S.lam_s.size() > 0) {
      lam_sum += S.lam_s.sum();
      multiplier_max = std::max(multiplier_max, S.lam_s.maxCoeff());
    }
    if (k < N_) multiplier_max = std::max({multiplier_max, inf_norm(S.pi), inf_norm(S.nu)});
  }
  scale_iter_ = std::max(scale_dual_, multiplier_max);
  return kkt_within_tolerance(
      kkt, std::max(scale_dual_, num_inequalities_ > 0 ? lam_sum / num_inequalities_ : 0.0));
}

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
