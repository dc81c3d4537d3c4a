#pragma once
// The nonlinear MPC (controller.type: nmpc, docs/model.md "Nonlinear MPC"): the two-stage MPC's
// problem (costs, rotor and tilt bounds, soft halfplanes, DARE terminal cost and terminal set)
// with the dynamics of the 12-state rigid body, x_{k+1} = phi(x_k, u_k, d_hat), by multiple
// shooting. Each SQP iteration linearises phi about a trajectory (exact sensitivities by forward
// AD) and solves the Gauss-Newton QP with the stage-varying A_k, B_k, b_k through the configured
// QP backend; the real-time iteration does one such iteration per control period, about the
// previous solution shifted by one step.
#include <vector>

#include "quadmpc/model/nonlinear_model.hpp"
#include "quadmpc/mpc/mpc_controller.hpp"
#include "quadmpc/solvers/nlp_solver.hpp"

namespace quadmpc::mpc {

/// What the nonlinear MPC adds to the linear one's data.
struct NmpcSettings {
  plant::QuadrotorParams params;  ///< the vehicle the controller is designed for
  double dt = 0.1;                ///< control period [s]
  int substeps = 2;               ///< RK4 steps per period in the prediction
  int iterations = 1;             ///< SQP iterations per control period (solver rti)
  NmpcSolver solver = NmpcSolver::kRti;  ///< ipopt: the NLP to convergence each period instead
};

class NmpcController final : public BasicMpcController<kFullStates> {
 public:
  using Base = BasicMpcController<kFullStates>;
  NmpcController(const MpcModel& model, const NmpcSettings& nmpc, std::unique_ptr<QpSolver> solver,
                 const solvers::SolverSettings& settings);
  const model::NonlinearModel& dynamics() const { return dynamics_; }

 protected:
  /// A_k, B_k and b_k = phi(xbar_k, ubar_k) - A_k xbar_k - B_k ubar_k about `around` (its x_0
  /// replaced by the estimate), or, without one, about the rollout of phi from the estimate
  /// under the LQR law about the target.
  void linearize(const ControlInput& in, const OcpSolution* around, OcpQp& qp) override;
  int iterations() const override { return nlp_ ? 1 : iterations_; }
  /// solver ipopt: the NLP of qp's costs and constraints with phi as the dynamics, from `start`
  /// or, without one, from the trajectory linearize() used; rti: the QP backend.
  solvers::SolveResult solve_problem(const OcpQp& qp, const OcpSolution* start, OcpSolution& out) override;

 private:
  model::NonlinearModel dynamics_;
  int iterations_;
  std::unique_ptr<solvers::NlpSolver> nlp_;  ///< solver ipopt only
  DisturbanceVector d_hat_ = DisturbanceVector::Zero();  ///< of the current step
  OcpSolution guess_;              ///< the NLP's primal start when no warm start is given
  std::vector<StateVector> xbar_;  ///< N + 1, preallocated for the longest horizon
  std::vector<InputVector> ubar_;  ///< N
};

}  // namespace quadmpc::mpc
