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

#include <chrono>
#include <mutex>
#include <sstream>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "quadmpc/solvers/ipopt_solver.hpp"
#include "solvers/ipopt_common.hpp"
#include "solvers/ipopt_nlp_tnlp.hpp"

namespace quadmpc::solvers {

namespace {

class IpoptNlpSolver final : public NlpSolver {
 public:
  explicit IpoptNlpSolver(const SolverSettings& settings)
      : settings_(settings),
        // No console journal at all unless verbose: nothing can print, banner included.
        app_(new Ipopt::IpoptApplication(/*create_console_out=*/settings.verbose)),
        tnlp_(new internal::NlpTnlp) {
    Ipopt::OptionsList& o = *app_->Options();
    o.SetStringValue("sb", "yes");  // the banner ignores print_level
    o.SetIntegerValue("print_level", settings.verbose ? 5 : 0);
    o.SetStringValue("linear_solver", "mumps");  // the only one in Debian's build
    o.SetIntegerValue("mumps_scaling", options_.mumps_scaling ? 77 : 0);
    o.SetNumericValue("tol", settings.tolerance);
    o.SetIntegerValue("max_iter", settings.max_iterations);
    o.SetStringValue("mu_strategy", options_.adaptive_mu ? "adaptive" : "monotone");
    o.SetStringValue("hessian_approximation", "exact");
    o.SetStringValue("hessian_constant", "no");
    o.SetStringValue("jac_c_constant", "no");  // the dynamics rows are nonlinear
    // Fixed variables (u_lb == u_ub) as equality rows, as the QP backend (their multipliers).
    o.SetStringValue("fixed_variable_treatment", "make_constraint");
    // No relaxation of the bounds (Ipopt's default relaxes each by 1e-8 relative): with it, a
    // soft row whose multiplier is the L1 weight (1e3) kept a complementarity residual of 1e-5,
    // and the final projection onto the original bounds left the dynamics violated by 5e-8.
    o.SetNumericValue("bound_relax_factor", 0.0);
    // Initialize from an empty stream, so a stray ./ipopt.opt cannot change the options.
    std::istringstream no_options_file;
    init_status_ = app_->Initialize(no_options_file);
  }

  ~IpoptNlpSolver() override {
    const std::lock_guard<std::mutex> lock(internal::mumps_mutex());
    app_ = nullptr;  // releases the algorithm and its MUMPS instance under the lock
    tnlp_ = nullptr;
  }
  IpoptNlpSolver(const IpoptNlpSolver&) = delete;
  IpoptNlpSolver& operator=(const IpoptNlpSolver&) = delete;

  std::string_view name() const override { return "ipopt"; }  // controller.nmpc.solver: ipopt

  SolveResult solve(const OcpQp& qp, const model::NonlinearModel& dynamics, const DisturbanceVector& d,
                    const OcpSolution* start, OcpSolution& solution) override {
    SolveResult result;
    // As the QP backend: Ipopt's own exceptions are a solver outcome (OptimizeTNLP catches
    // those of the callbacks and returns a status); bad data is SolveError::kInvalidProblem.
    try {
      solve_impl(qp, dynamics, d, start, solution, result);
    } catch (const Ipopt::IpoptException& e) {
      result.status = SolveStatus::kNumericalError;
      result.detail = "Ipopt exception: " + e.Message();
    }
    return result;
  }

 private:
  void solve_impl(const OcpQp& qp, const model::NonlinearModel& dynamics, const DisturbanceVector& d,
                  const OcpSolution* start, OcpSolution& solution, SolveResult& result) {
    std::string invalid = ocp::validate(qp);
    if (invalid.empty() && !d.allFinite()) invalid = "d: not finite";
    if (!invalid.empty()) {
      result.error = SolveError::kInvalidProblem;
      result.detail = invalid;
      if (qp.horizon >= 0 && static_cast<int>(qp.stages.size()) >= qp.horizon + 1)
        solution.resize_like(qp);
      return;
    }
    solution.resize_like(qp);
    if (init_status_ != Ipopt::Solve_Succeeded) {
      result.status = SolveStatus::kNumericalError;
      result.detail = std::string("Ipopt Initialize failed: ") + internal::ipopt_status_name(init_status_);
      return;
    }

    tnlp_->set_problem(qp, dynamics, d, start, settings_.warm_start, solution);
    Ipopt::OptionsList& o = *app_->Options();
    if (tnlp_->has_multiplier_start()) {
      o.SetStringValue("warm_start_init_point", "yes");
      o.SetNumericValue("mu_init", options_.warm_mu_init);
      for (const char* opt : {"warm_start_bound_push", "warm_start_bound_frac",
                              "warm_start_slack_bound_push", "warm_start_slack_bound_frac",
                              "warm_start_mult_bound_push"})
        o.SetNumericValue(opt, options_.warm_bound_push);
    } else {
      o.SetStringValue("warm_start_init_point", "no");
      o.SetNumericValue("mu_init", 0.1);  // Ipopt's default
    }
    // The quadratic terminal row makes the inequality Jacobian vary with x.
    o.SetStringValue("jac_d_constant", qp.terminal.active ? "no" : "yes");

    Ipopt::ApplicationReturnStatus status;
    std::chrono::steady_clock::time_point t0, t1;
    {
      const std::lock_guard<std::mutex> lock(internal::mumps_mutex());
      t0 = std::chrono::steady_clock::now();  // time inside the lock: the solve itself
      status = app_->OptimizeTNLP(tnlp_);
      t1 = std::chrono::steady_clock::now();
    }
    result.solve_time_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

    result.status = internal::map_status(status);
    result.detail = internal::ipopt_status_name(status);
    if (status == Ipopt::Solved_To_Acceptable_Level)
      result.detail +=
          ": converged only to Ipopt's acceptable tolerances (acceptable_tol, "
          "acceptable_iter consecutive iterations), not to tol; check the residuals";
    if (start != nullptr && !tnlp_->has_primal_start())
      result.detail += " (start ignored: another horizon, or not finite)";
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
    if (Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
    if (!tnlp_->finalized()) {
      if (result.status == SolveStatus::kSolved) result.status = SolveStatus::kNumericalError;
      result.detail += " (no solution returned)";
    }
    result.objective = ocp::objective(qp, solution);
    result.residuals = ocp::kkt_residuals(linearized_at(qp, dynamics, d, solution), solution);
  }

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
  IpoptOptions options_;  // the QP backend's measured defaults (warm-start push, mu_init, ...)
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<internal::NlpTnlp> tnlp_;
  Ipopt::ApplicationReturnStatus init_status_ = Ipopt::Internal_Error;
  OcpQp lin_;  ///< the QP whose KKT residuals are reported
};

}  // namespace

std::unique_ptr<NlpSolver> make_ipopt_nlp_solver(const SolverSettings& settings) {
  return std::make_unique<IpoptNlpSolver>(settings);
}

}  // namespace quadmpc::solvers
