// The riccati IPM's Newton step with the factors of factorization.cpp: the right-hand side, the
// Riccati vector passes, iterative refinement on the condensed system, the directions of the
// inequalities and the step to the boundary, and a step's effect without taking it.
#include "solvers/riccati/ipm.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

void RiccatiIpm::build_rhs(const OcpQp& qp, double sigma_mu) {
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

void RiccatiIpm::apply_hessian(const OcpQp& qp, int k, StateVector& hx,
                               InputVector& hu) const {
  const Stage& st = qp.stages[k];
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

void RiccatiIpm::riccati_solve(const OcpQp& qp, bool with_nu) {
  // Backward vector pass with the square-root factors of factorize(). The inputs fixed by the
  // equality, du_p = Yb R^-T (-rhs_eq), enter as an offset of the dynamics and the gradients.
  stages_[N_].p = stages_[N_].rhs_x;
  for (int k = N_ - 1; k >= 0; --k) {
    const Stage& st = qp.stages[k];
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
    const Stage& st = qp.stages[k];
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

void RiccatiIpm::compute_nu(const OcpQp& qp) {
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

double RiccatiIpm::condensed_residual(const OcpQp& qp) {
  // In place: rhs := rhs + K z for the current solution z = (dx, du, pi_lin, nu_lin).
  double res = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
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

void RiccatiIpm::recover_inequalities(const OcpQp& qp) {
  // The largest step to the boundary is taken stage by stage while the directions are at hand.
  double alpha = 1e300;
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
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

void RiccatiIpm::solve_newton(const OcpQp& qp, double sigma_mu, int refinement_passes) {
  build_rhs(qp, sigma_mu);
  // The predictor (no refinement) only needs the primal direction and the inequality
  // multipliers for its step length: nu_lin is left out there.
  const bool with_nu = refinement_passes > 0;
  riccati_solve(qp, with_nu);
  if (refinement_passes > 0) refine(qp, refinement_passes);
  recover_inequalities(qp);
}

void RiccatiIpm::refine(const OcpQp& qp, int refinement_passes) {
  // Iterative refinement on the condensed system (the Riccati solve is linear in its
  // right-hand side): near convergence lam / t reaches 1e10 and one pass leaves residuals of
  // eps * cond; each pass solves K dz = -residual with the same factors and adds dz.
  const double target = 1e-2 * settings_.tolerance * scale_iter_;
  double res = condensed_residual(qp);
  if (res > target) {
    // op(accumulated part, direction part) on the four parts of every stage's direction.
    const auto each_part = [&](auto op) {
      for (int k = 0; k <= N_; ++k) {
        StageWork& S = stages_[k];
        op(S.acc_dx, S.dx);
        op(S.acc_du, S.du);
        op(S.acc_pi, S.pi_lin);
        op(S.acc_nu, S.nu_lin);
      }
    };
    each_part([](auto& acc, const auto& d) { acc = d; });
    for (int pass = 0; pass < refinement_passes && res > target; ++pass) {
      riccati_solve(qp, true);
      each_part([](auto& acc, const auto& d) { acc += d; });
      res = condensed_residual(qp);
    }
    each_part([](const auto& acc, auto& d) { d = acc; });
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

namespace {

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

}  // namespace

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

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
