#include "quadmpc/mpc/nmpc_controller.hpp"

#include <algorithm>

namespace quadmpc::mpc {

NmpcController::NmpcController(const MpcModel& model, const NmpcSettings& nmpc, std::unique_ptr<QpSolver> solver,
                               const solvers::SolverSettings& settings)
    : Base(model, std::move(solver), settings),
      dynamics_(nmpc.params, nmpc.dt, nmpc.substeps),
      iterations_(nmpc.iterations),
      nlp_(nmpc.solver == NmpcSolver::kIpopt ? solvers::make_ipopt_nlp_solver(settings) : nullptr) {
  const std::size_t n = static_cast<std::size_t>(std::max(model.stage1_horizon, model.stage2_horizon));
  xbar_.resize(n + 1);
  ubar_.resize(n);
}

void NmpcController::linearize(const ControlInput& in, const OcpSolution* around, OcpQp& qp) {
  const int N = qp.horizon;
  const std::size_t n = static_cast<std::size_t>(N);
  d_hat_ = in.d_hat;
  xbar_[0] = qp.x0;
  if (around) {
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0) xbar_[k] = around->x[k];
      ubar_[k] = around->u[k];
    }
  } else {
    // No trajectory yet (the first step, a new horizon, after a fallback): roll the model out
    // under the LQR law about the target, clipped to the rotor bounds.
    ControlInput at = in;
    for (std::size_t k = 0; k < n; ++k) {
      at.x_hat = xbar_[k];
      ubar_[k] = lqr_law(model(), at);
      xbar_[k + 1] = dynamics_.step(xbar_[k], ubar_[k], in.d_hat);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    ocp::BasicStage<kFullStates>& st = qp.stages[k];
    const StateVector next = dynamics_.linearize(xbar_[k], ubar_[k], in.d_hat, st.A, st.B);
    st.b = next - st.A * xbar_[k] - st.B * ubar_[k];
  }
}

solvers::SolveResult NmpcController::solve_problem(const OcpQp& qp, const OcpSolution* start, OcpSolution& out) {
  if (!nlp_) return Base::solve_problem(qp, start, out);
  if (!start) {
    // The trajectory of the linearisation (the shifted plan or the LQR rollout), no multipliers.
    guess_.resize_like(qp);
    const std::size_t n = static_cast<std::size_t>(qp.horizon);
    for (std::size_t k = 0; k < n; ++k) guess_.u[k] = ubar_[k];
    for (std::size_t k = 0; k <= n; ++k) guess_.x[k] = xbar_[k];
    guess_.x[n] = dynamics_.step(xbar_[n - 1], ubar_[n - 1], d_hat_);
    start = &guess_;
  }
  return nlp_->solve(qp, dynamics_, d_hat_, start, out);
}

}  // namespace quadmpc::mpc
