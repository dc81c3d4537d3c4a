// The riccati IPM's residuals: the KKT residuals of the current iterate and their norms, and the
// hard constraint violation of its primal.
#include "solvers/riccati/ipm.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

double RiccatiIpm::hard_violation(const OcpQp& qp) const {
  double v = 0.0;
  const auto positive = [](const auto& e) { return e.cwiseMax(0.0).sum(); };
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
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

RiccatiIpm::Norms RiccatiIpm::compute_residuals(const OcpQp& qp) {
  Norms n;
  double comp_sum = 0.0, lam_sum = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const Stage& st = qp.stages[k];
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

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
