// The Ipopt backend: one IpoptApplication and one TNLP per solver object, reused across solves.
#include "quadmpc/solvers/ipopt_solver.hpp"

#include <chrono>
#include <mutex>
#include <sstream>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "solvers/ipopt_common.hpp"
#include "solvers/ipopt_tnlp.hpp"

namespace quadmpc::solvers {

namespace internal {

const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

SolveStatus map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:  // detail says so; the residuals tell how close
      return SolveStatus::kSolved;
    case Ipopt::Maximum_Iterations_Exceeded: return SolveStatus::kIterationLimit;
    case Ipopt::Infeasible_Problem_Detected: return SolveStatus::kInfeasible;
    default: return SolveStatus::kNumericalError;
  }
}

/// Debian's sequential MUMPS 5.5 keeps state in Fortran module variables (dmumps_load's
/// LOAD_FLOPS, ...): two factorisations running at once in one process crash it (measured:
/// SIGSEGV in dmumps_load_update, or "PB allocation in DMUMPS_LOAD_INIT" followed by a Fortran
/// runtime error that exits the process; see test_ipopt.cpp). Ipopt 3.11 itself is
/// thread-safe per application (its tag counter is thread-local) and takes no such lock
/// (Ipopt >= 3.14 does). So every call that can reach MUMPS (OptimizeTNLP, and destroying an
/// application, which terminates its MUMPS instance) holds this process-wide lock: concurrent
/// solver objects are safe but run one at a time. Parallel sweeps need processes.
std::mutex& mumps_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace internal

namespace {

using internal::ipopt_status_name;
using internal::map_status;
using internal::mumps_mutex;

template <int NX>
class IpoptSolver final : public BasicQpSolver<NX> {
 public:
  IpoptSolver(const SolverSettings& settings, const IpoptOptions& options)
      : settings_(settings), options_(options),
        // No console journal at all unless verbose: nothing can print, banner included.
        app_(new Ipopt::IpoptApplication(/*create_console_out=*/settings.verbose)),
        tnlp_(new internal::OcpTnlp<NX>) {
    Ipopt::OptionsList& o = *app_->Options();
    o.SetStringValue("sb", "yes");  // the banner ignores print_level
    o.SetIntegerValue("print_level", settings.verbose ? 5 : 0);
    o.SetStringValue("linear_solver", "mumps");  // the only one in Debian's build
    o.SetIntegerValue("mumps_scaling", options.mumps_scaling ? 77 : 0);
    o.SetNumericValue("tol", settings.tolerance);
    o.SetIntegerValue("max_iter", settings.max_iterations);
    o.SetStringValue("mu_strategy", options.adaptive_mu ? "adaptive" : "monotone");
    o.SetStringValue("jac_c_constant", "yes");  // equalities are linear
    // Fixed variables (u_lb == u_ub) as equality rows: Ipopt 3.11's default make_parameter
    // removes them and returns no bound multipliers for them.
    o.SetStringValue("fixed_variable_treatment", "make_constraint");
    // Initialize from an empty stream, so a stray ./ipopt.opt cannot change the options.
    std::istringstream no_options_file;
    init_status_ = app_->Initialize(no_options_file);
  }

  ~IpoptSolver() override {
    const std::lock_guard<std::mutex> lock(mumps_mutex());
    app_ = nullptr;  // releases the algorithm and its MUMPS instance under the lock
    tnlp_ = nullptr;
  }
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  std::string_view name() const override { return "ipopt"; }

  SolveResult solve(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>* warm_start,
                    ocp::BasicOcpSolution<NX>& solution) override {
    SolveResult result;
    // Only Ipopt's own exceptions are a solver outcome (OptimizeTNLP catches those of the
    // callbacks itself and returns a status). The project's code on this path throws nothing
    // of its own (bad data is SolveError::kInvalidProblem); anything else, std::bad_alloc
    // included, is not a solve outcome and propagates.
    try {
      solve_impl(qp, warm_start, solution, result);
    } catch (const Ipopt::IpoptException& e) {
      result.status = SolveStatus::kNumericalError;
      result.detail = "Ipopt exception: " + e.Message();
    }
    return result;
  }

 private:
  void solve_impl(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>* warm_start,
                  ocp::BasicOcpSolution<NX>& solution, SolveResult& result) {
    const std::string invalid = ocp::validate(qp);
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
      result.detail = std::string("Ipopt Initialize failed: ") + ipopt_status_name(init_status_);
      return;
    }

    tnlp_->set_problem(qp, settings_.warm_start ? warm_start : nullptr, solution);
    const bool warm = tnlp_->has_warm_start();
    Ipopt::OptionsList& o = *app_->Options();
    if (warm) {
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
    // The quadratic terminal row makes the Hessian and the inequality Jacobian vary with x.
    const char* constant = qp.terminal.active ? "no" : "yes";
    o.SetStringValue("hessian_constant", constant);
    o.SetStringValue("jac_d_constant", constant);

    Ipopt::ApplicationReturnStatus status;
    std::chrono::steady_clock::time_point t0, t1;
    {
      const std::lock_guard<std::mutex> lock(mumps_mutex());
      t0 = std::chrono::steady_clock::now();  // time inside the lock: the solve itself
      status = app_->OptimizeTNLP(tnlp_);
      t1 = std::chrono::steady_clock::now();
    }
    result.solve_time_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

    result.status = map_status(status);
    result.detail = ipopt_status_name(status);
    if (status == Ipopt::Solved_To_Acceptable_Level)
      result.detail +=
          ": converged only to Ipopt's acceptable tolerances (acceptable_tol, "
          "acceptable_iter consecutive iterations), not to tol; check the residuals";
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
    if (Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
    if (!tnlp_->finalized()) {
      if (result.status == SolveStatus::kSolved) result.status = SolveStatus::kNumericalError;
      result.detail += " (no solution returned)";
    }
    result.objective = ocp::objective(qp, solution);
    result.residuals = ocp::kkt_residuals(qp, solution);
  }

  SolverSettings settings_;
  IpoptOptions options_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<internal::OcpTnlp<NX>> tnlp_;
  Ipopt::ApplicationReturnStatus init_status_ = Ipopt::Internal_Error;
};

}  // namespace

template <int NX>
std::unique_ptr<BasicQpSolver<NX>> make_ipopt_solver(const SolverSettings& settings,
                                                     const IpoptOptions& options) {
  return std::make_unique<IpoptSolver<NX>>(settings, options);
}
template std::unique_ptr<BasicQpSolver<kPaperStates>> make_ipopt_solver(const SolverSettings&,
                                                                       const IpoptOptions&);
template std::unique_ptr<BasicQpSolver<kFullStates>> make_ipopt_solver(const SolverSettings&,
                                                                      const IpoptOptions&);

}  // namespace quadmpc::solvers
