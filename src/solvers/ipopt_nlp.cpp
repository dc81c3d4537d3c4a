// The nonlinear MPC's NLP solved by Ipopt to convergence (solvers/nlp_solver.hpp): one
// IpoptApplication and one TNLP (ipopt_nlp_tnlp.hpp) per solver object, reused across solves.
//
// Start: without `start`, x_k = x0, u_k = 0 (hover thrust), each soft row's slack at its
// violation there. A start of qp's horizon with finite x, u gives the primal start (slacks from
// its s where the row counts match); one of another horizon or with a non-finite x, u is
// ignored (cold start; detail says so). Its multipliers warm-start Ipopt
// (warm_start_init_point, the QP backend's IpoptOptions: mu_init 1e-6, pushes 1e-8) when
// settings.warm_start and they are sized like qp's, finite and not all zero; otherwise Ipopt
// computes its own initial multipliers from the primal start.
#include "quadmpc/solvers/nlp_solver.hpp"

#include <string>

#include "solvers/ipopt_common.hpp"
#include "solvers/ipopt_nlp_tnlp.hpp"

namespace quadmpc::solvers {

namespace {

class IpoptNlpSolver final : public NlpSolver {
 public:
  // The QP backend's IpoptOptions: its measured defaults (warm-start push, mu_init, ...).
  explicit IpoptNlpSolver(const SolverSettings& settings)
      : settings_(settings), tnlp_(new internal::NlpTnlp), ipopt_(settings, IpoptOptions{}) {
    const Ipopt::SmartPtr<Ipopt::OptionsList> o = ipopt_.options();
    o->SetStringValue("hessian_approximation", "exact");
    o->SetStringValue("hessian_constant", "no");
    o->SetStringValue("jac_c_constant", "no");  // the dynamics rows are nonlinear
    // No relaxation of the bounds (Ipopt's default relaxes each by 1e-8 relative): with it, a
    // soft row whose multiplier is the L1 weight (1e3) kept a complementarity residual of 1e-5,
    // and the final projection onto the original bounds left the dynamics violated by 5e-8.
    o->SetNumericValue("bound_relax_factor", 0.0);
    ipopt_.initialize();
  }

  std::string_view name() const override { return "ipopt"; }  // controller.nmpc.solver: ipopt

  SolveResult solve(const OcpQp& qp, const model::NonlinearModel& dynamics, const DisturbanceVector& d,
                    const OcpSolution* start, OcpSolution& solution) override {
    return internal::IpoptApp::guarded([&](SolveResult& result) {
      std::string invalid = ocp::validate(qp);
      if (invalid.empty() && !d.allFinite()) invalid = "d: not finite";
      if (!ipopt_.ready(invalid, qp, solution, result)) return;
      tnlp_->set_problem(qp, dynamics, d, start, settings_.warm_start, solution);
      // The quadratic terminal row makes the inequality Jacobian vary with x.
      ipopt_.options()->SetStringValue("jac_d_constant", qp.terminal.active ? "no" : "yes");
      ipopt_.optimize(*tnlp_,
                      start != nullptr && !tnlp_->has_primal_start()
                          ? " (start ignored: another horizon, or not finite)"
                          : "",
                      result);
      result.objective = ocp::objective(qp, solution);
      result.residuals = ocp::kkt_residuals(linearized_at(qp, dynamics, d, solution), solution);
    });
  }

 private:
  /// qp with its dynamics rows phi linearised at sol: A_k, B_k the exact sensitivities and
  /// b_k = phi(x_k, u_k) - A_k x_k - B_k u_k. Its KKT conditions at sol are the NLP's.
  const OcpQp& linearized_at(const OcpQp& qp, const model::NonlinearModel& dynamics,
                             const DisturbanceVector& d, const OcpSolution& sol) {
    const int N = qp.horizon;
    lin_.resize(N);  // stage storage is reused: no allocation once grown
    lin_.x0 = qp.x0;
    lin_.terminal = qp.terminal;
    for (int k = 0; k <= N; ++k) {
      ocp::BasicStage<kFullStates>& st = lin_.stages[k];
      st = qp.stages[k];
      if (k == N) continue;
      const model::NonlinearModel::State next = dynamics.linearize(sol.x[k], sol.u[k], d, st.A, st.B);
      st.b = next - st.A * sol.x[k] - st.B * sol.u[k];
    }
    return lin_;
  }

  SolverSettings settings_;
  Ipopt::SmartPtr<internal::NlpTnlp> tnlp_;
  internal::IpoptApp ipopt_;  // destroyed first: the TNLP outlives the application
  OcpQp lin_;  ///< the QP whose KKT residuals are reported
};

}  // namespace

std::unique_ptr<NlpSolver> make_ipopt_nlp_solver(const SolverSettings& settings) {
  return std::make_unique<IpoptNlpSolver>(settings);
}

}  // namespace quadmpc::solvers
