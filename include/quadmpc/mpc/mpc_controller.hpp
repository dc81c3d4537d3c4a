#pragma once
// The two-stage MPC of the paper (Sec. III, docs/model.md): builds the stage-wise
// QP for the current estimate, target and free region, solves it with the configured backend,
// and falls back (shifted previous plan, then LQR about the target) when a solve fails.
#include <memory>
#include <string>

#include "quadmpc/mpc/controller.hpp"

namespace quadmpc::mpc {

/// The two-stage MPC.
class MpcController final : public Controller {
 public:
  MpcController(const MpcModel& model, SolverKind solver, const solvers::SolverSettings& settings);
  MpcController(const MpcModel& model, std::unique_ptr<solvers::QpSolver> solver,
                const solvers::SolverSettings& settings);
  /// One control step: build, solve, validate, fall back if needed.
  ControlOutput step(const ControlInput& in) override;
  const ocp::OcpQp* last_qp() const override { return &qp_; }
  const ocp::OcpSolution* last_qp_warm_start() const override { return last_warm_start(); }
  /// The QP built at the last step (for recording and tests).
  const ocp::OcpQp& last_problem() const { return qp_; }
  const ocp::OcpSolution& last_solution() const { return solution_; }
  /// The warm start passed to the last solve (null when it ran cold).
  const ocp::OcpSolution* last_warm_start() const { return have_warm_ ? &warm_ : nullptr; }
  /// Fills qp for in (public so tests can check the formulation).
  void build(const ControlInput& in, ocp::OcpQp& qp) const;
  /// Replaces the backend (tests: fault injection).
  void set_solver(std::unique_ptr<solvers::QpSolver> solver) { solver_ = std::move(solver); }

 private:
  bool usable(const ocp::OcpQp& qp, const ocp::OcpSolution& sol, const solvers::SolveResult& r) const;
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
