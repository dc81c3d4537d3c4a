#pragma once
// The two-stage MPC of the paper (Sec. III, PAPER_NOTES "Two stages"): builds the stage-wise
// QP for the current estimate, target and free region, solves it with the configured backend,
// and falls back (shifted previous plan, then LQR about the target) when a solve fails.
#include <memory>
#include <string>

#include "quadmpc/obstacles/free_region.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::mpc {

/// The constant data of the controller (from the scenario's design).
struct MpcModel {
  StateMatrix A;
  InputMatrix B;
  DisturbanceMatrix Bd;
  StateMatrix Q;            ///< stage weight (x - x_r)'Q(x - x_r)
  InputWeightMatrix R;      ///< stage weight (u - u_r)'R(u - u_r)
  StateMatrix P;            ///< DARE terminal weight (stage 2)
  GainMatrix K;             ///< LQR gain, u = u_r - K (x - x_r)
  StateVector x_lb, x_ub;   ///< state bounds (tilt) [rad], +-inf elsewhere
  InputVector u_lb, u_ub;   ///< input deviation bounds [N]
  double soft_penalty = 1e3;  ///< L1 weight of a halfplane violation [1/m]
  int stage1_horizon = 10;
  int stage2_horizon = 30;
  bool zero_yaw_torque = true;  ///< E u = 0 with E = [1, -1, 1, -1]
};

/// What the loop knows at this step.
struct MpcInput {
  StateVector x_hat = StateVector::Zero();       ///< estimated model state
  DisturbanceVector d_hat = DisturbanceVector::Zero();  ///< estimated wind [m/s^2]
  StateVector x_r = StateVector::Zero();         ///< target state
  InputVector u_r = InputVector::Zero();         ///< target input deviation [N]
  const obstacles::FreeRegion* region = nullptr;  ///< halfplanes on every predicted x-y
  bool stage2 = false;          ///< horizon N2 with terminal cost P and terminal set
  double terminal_level = 0.0;  ///< c of e'Pe <= c (stage 2; <= 0 disables the set)
};

enum class InputSource {
  kOptimal,       ///< first input of a successful solve
  kShiftedPlan,   ///< fallback: the previous successful plan, shifted
  kLqr,           ///< fallback: u_r - K (x_hat - x_r), clipped to the bounds
};
std::string_view to_string(InputSource source);

struct MpcOutput {
  InputVector u = InputVector::Zero();  ///< input deviation to apply [N], always finite
  InputSource source = InputSource::kOptimal;
  solvers::SolveResult result;          ///< of the (last) solve this step
  bool terminal_relaxed = false;        ///< stage 2 solve retried without the terminal set
  int failed_solves = 0;                ///< solves this step that were not usable (bad status, or
                                        ///< a "solved" answer that was non-finite or misshapen)
  double max_soft_violation = 0.0;      ///< largest halfplane slack in the plan [m]
};

class MpcController {
 public:
  MpcController(const MpcModel& model, SolverKind solver, const solvers::SolverSettings& settings);
  /// One control step: build, solve, validate, fall back if needed.
  MpcOutput step(const MpcInput& in);
  /// The QP built at the last step (for recording and tests).
  const ocp::OcpQp& last_problem() const { return qp_; }
  const ocp::OcpSolution& last_solution() const { return solution_; }
  /// The warm start passed to the last solve (null when it ran cold).
  const ocp::OcpSolution* last_warm_start() const { return have_warm_ ? &warm_ : nullptr; }
  /// Fills qp for in (public so tests can check the formulation).
  void build(const MpcInput& in, ocp::OcpQp& qp) const;
  /// Replaces the backend (tests: fault injection).
  void set_solver(std::unique_ptr<solvers::QpSolver> solver) { solver_ = std::move(solver); }

 private:
  bool usable(const ocp::OcpQp& qp, const ocp::OcpSolution& sol, const solvers::SolveResult& r) const;
  InputVector lqr_input(const MpcInput& in) const;
  void shift_into_warm_start(const ocp::OcpQp& qp);

  MpcModel model_;
  std::unique_ptr<solvers::QpSolver> solver_;
  solvers::SolverSettings settings_;
  ocp::OcpQp qp_;
  ocp::OcpSolution solution_;
  ocp::OcpSolution warm_;
  bool have_warm_ = false;
  ocp::OcpSolution plan_;   ///< last successful solution
  int plan_age_ = -1;       ///< steps since plan_ was computed (-1: none)
};

}  // namespace quadmpc::mpc
