// The riccati IPM's iterate: the cold or warm start, the corrector terms and the step, the
// written solution, and whether a warm start fits the problem.
#include "solvers/riccati/ipm.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

void RiccatiIpm::initialize(const OcpQp& qp, const OcpSolution* ws, bool allow_lqr) {
  const bool warm = ws != nullptr;
  const double floor = warm ? options_.warm_slack : options_.initial_slack;
  const double mu0 = warm ? options_.warm_mu : options_.initial_mu;
  const bool duals = warm && options_.warm_start_duals;

  // Primal: the warm start, or the unconstrained LQ optimum (one Newton step with every
  // multiplier at zero), falling back to a rollout of the smallest admissible inputs.
  stages_[0].x = qp.x0;
  for (int k = 0; k < N_; ++k) {
    const Stage& st = qp.stages[k];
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
    const Stage& st = qp.stages[k];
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
    const double level = std::max(qp.terminal.level, 1e-3);
    if (warm && std::isfinite(ws->mu_terminal)) {
      // The warm start's terminal pair comes from its own multiplier, not from its primal: under
      // sensor noise the target (the ellipsoid's centre) and x_0 move from step to step, so the
      // shifted x_N often lies just outside the set where the solution's x_N lies inside it.
      // Flooring the slack there (t = warm_slack level, lam = warm_mu / t = 1e5) started the
      // solve far from any central point: on a noisy climb a median of 15 stage-2 iterations,
      // against 3 with this pair (docs/speed.md). lam keeps the previous
      // solution's value (active set: large; inactive: ~0), t puts the pair on the warm start's
      // central path lam t = warm_mu within (0, level]; h + t = r carries the mismatch.
      terminal_.lam = std::max(ws->mu_terminal, kTerminalMultiplierFloor);
      terminal_.t = std::clamp(mu0 / terminal_.lam, floor * level, level);
    } else {
      const StateVector e = stages_[N_].x - qp.terminal.center;
      const double h = e.dot(qp.terminal.P * e) - qp.terminal.level;
      terminal_.t = std::max(-h, floor * level);
      terminal_.lam = mu0 / terminal_.t;
    }
  }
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

void RiccatiIpm::write_solution(const OcpQp& qp, OcpSolution& sol) const {
  // Every field is assigned below; resize_like only when the outer sizes differ.
  const auto n1 = static_cast<std::size_t>(N_ + 1), n0 = static_cast<std::size_t>(N_);
  if (sol.x.size() != n1 || sol.u.size() != n0 || sol.s.size() != n1 || sol.pi.size() != n0 ||
      sol.mu_x_lb.size() != n1 || sol.mu_x_ub.size() != n1 || sol.mu_u_lb.size() != n0 ||
      sol.mu_u_ub.size() != n0 || sol.mu_g.size() != n1 || sol.mu_s.size() != n1 ||
      sol.nu.size() != n0) {
    sol.resize_like(qp);
  }
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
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

bool RiccatiIpm::warm_start_matches(const OcpQp& qp, const OcpSolution& ws) const {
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
