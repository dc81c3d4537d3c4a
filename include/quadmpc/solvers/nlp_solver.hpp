#pragma once
// The nonlinear MPC's NLP solved to convergence (controller.nmpc.solver: ipopt), the reference
// that the real-time iteration is measured against (docs/model.md, "Nonlinear MPC"):
//
//   the OcpQp's objective, state and input bounds, general rows (soft ones with their exact L1
//   slack penalty), input equalities and terminal set, with its linear dynamics rows
//   x_{k+1} = A_k x_k + B_k u_k + b_k replaced by x_{k+1} = phi(x_k, u_k, d) (the
//   NonlinearModel's RK4 steps), x_0 = qp.x0.
//
// The solution uses OcpSolution's variables and multiplier convention (ocp/ocp_qp.hpp), pi_k
// being the multiplier of phi(x_k, u_k, d) - x_{k+1} = 0; so at a KKT point of the NLP, sol is a
// KKT point of the QP whose dynamics rows are phi linearised at sol, and the residuals reported
// are ocp::kkt_residuals of that QP.
#include <memory>
#include <string_view>

#include "quadmpc/model/nonlinear_model.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::solvers {

class NlpSolver {
 public:
  using OcpQp = ocp::BasicOcpQp<kFullStates>;
  using OcpSolution = ocp::BasicOcpSolution<kFullStates>;
  virtual ~NlpSolver() = default;
  virtual std::string_view name() const = 0;
  /// Solves the NLP above. `start` (may be null) is a point of qp's sizes to start from: its
  /// primal part always, its multipliers as the solver's warm start when it has them; null
  /// starts from x_k = x0, u_k = 0. `solution` is resized and filled whatever the status; a
  /// solver failure is a status, never an exception.
  virtual SolveResult solve(const OcpQp& qp, const model::NonlinearModel& dynamics, const DisturbanceVector& d,
                            const OcpSolution* start, OcpSolution& solution) = 0;
};

/// Ipopt on the NLP with exact derivatives: the dynamics' Jacobians and the second derivatives
/// of the Lagrangian by forward automatic differentiation through the RK4 steps. Thread safety
/// as make_ipopt_solver (one process-wide lock around each solve).
std::unique_ptr<NlpSolver> make_ipopt_nlp_solver(const SolverSettings& settings);

}  // namespace quadmpc::solvers
