#pragma once
// The two-stage MPC of the paper (Sec. III, docs/model.md): builds the stage-wise
// QP for the current estimate, target and free region, solves it with the configured backend,
// and falls back (shifted previous plan, then LQR about the target) when a solve fails.
#include <memory>
#include <string>

#include "quadmpc/mpc/controller.hpp"

namespace quadmpc::mpc {

/// The two-stage MPC. The nonlinear MPC (nmpc_controller.hpp) is this controller with the QP's
/// dynamics rows relinearised about a trajectory before each of its SQP iterations.
template <int NX>
class BasicMpcController : public BasicController<NX> {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using MpcModel = BasicMpcModel<NX>;
  using ControlInput = BasicControlInput<NX>;
  using OcpQp = ocp::BasicOcpQp<NX>;
  using OcpSolution = ocp::BasicOcpSolution<NX>;
  using QpSolver = solvers::BasicQpSolver<NX>;
  BasicMpcController(const MpcModel& model, SolverKind solver, const solvers::SolverSettings& settings);
  BasicMpcController(const MpcModel& model, std::unique_ptr<QpSolver> solver,
                const solvers::SolverSettings& settings);
  /// One control step: build, solve, validate, fall back if needed.
  ControlOutput step(const ControlInput& in) override;
  const OcpQp* last_qp() const override { return &qp_; }
  const OcpSolution* last_qp_warm_start() const override { return last_warm_start(); }
  /// The QP built at the last step (for recording and tests).
  const OcpQp& last_problem() const { return qp_; }
  const OcpSolution& last_solution() const { return solution_; }
  /// The warm start passed to the last solve (null when it ran cold).
  const OcpSolution* last_warm_start() const { return have_warm_ ? &warm_ : nullptr; }
  /// Fills qp for in (public so tests can check the formulation).
  void build(const ControlInput& in, OcpQp& qp) const;
  /// Replaces the backend (tests: fault injection).
  void set_solver(std::unique_ptr<QpSolver> solver) { solver_ = std::move(solver); }

 protected:
  /// The nonlinear MPC's hook: sets the dynamics rows of qp (A_k, B_k, b_k, k < N) by
  /// linearising about `around` (x: N + 1 states, u: N inputs), or about a trajectory of its own
  /// when `around` is null. The linear MPC keeps the rows build() wrote.
  virtual void linearize(const ControlInput& in, const OcpSolution* around, OcpQp& qp) {
    (void)in, (void)around, (void)qp;
  }
  /// QPs per control step: 1 for the linear MPC, whose QP is the problem itself.
  virtual int iterations() const { return 1; }
  /// One solve of the step's problem from `start` (may be null) into `out`: the QP backend on qp
  /// (the nonlinear MPC's Ipopt reference solves its NLP instead).
  virtual solvers::SolveResult solve_problem(const OcpQp& qp, const OcpSolution* start, OcpSolution& out) {
    return solver_->solve(qp, start, out);
  }
  const MpcModel& model() const { return model_; }

 private:
  bool usable(const OcpQp& qp, const OcpSolution& sol, const solvers::SolveResult& r) const;
  void shift_into_warm_start(const OcpQp& qp);
  /// One QP of the step (with the terminal relaxation); true when its solution is usable.
  bool solve_once(const OcpSolution* start, ControlOutput& out);

  MpcModel model_;
  std::unique_ptr<QpSolver> solver_;
  solvers::SolverSettings settings_;
  OcpQp qp_;
  OcpSolution solution_;
  OcpSolution warm_;
  bool have_warm_ = false;
  OcpSolution plan_;   ///< last successful solution
  int plan_age_ = -1;       ///< steps since plan_ was computed (-1: none)
};
using MpcController = BasicMpcController<kStates>;

}  // namespace quadmpc::mpc
