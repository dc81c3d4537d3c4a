#include "solvers/ipopt_common.hpp"

#include <chrono>
#include <mutex>
#include <sstream>

#include <IpSolveStatistics.hpp>

namespace quadmpc::solvers::internal {

namespace {

/// Solved (also to Ipopt's acceptable level), iteration limit, infeasible, else numerical error.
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

}  // namespace

const char* IpoptApp::status_name(Ipopt::ApplicationReturnStatus s) {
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

IpoptApp::IpoptApp(const SolverSettings& settings, const IpoptOptions& options)
    : options_(options),
      app_(new Ipopt::IpoptApplication(/*create_console_out=*/settings.verbose)) {
  Ipopt::OptionsList& o = *app_->Options();
  o.SetStringValue("sb", "yes");  // the banner ignores print_level
  o.SetIntegerValue("print_level", settings.verbose ? 5 : 0);
  o.SetStringValue("linear_solver", "mumps");  // the only one in Debian's build
  o.SetIntegerValue("mumps_scaling", options.mumps_scaling ? 77 : 0);
  o.SetNumericValue("tol", settings.tolerance);
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetStringValue("mu_strategy", options.adaptive_mu ? "adaptive" : "monotone");
  // Fixed variables as equality rows: Ipopt 3.11's default make_parameter removes them and
  // returns no bound multipliers for them.
  o.SetStringValue("fixed_variable_treatment", "make_constraint");
}

IpoptApp::~IpoptApp() {
  const std::lock_guard<std::mutex> lock(mumps_mutex());
  app_ = nullptr;
}

void IpoptApp::initialize() {
  std::istringstream no_options_file;
  init_status_ = app_->Initialize(no_options_file);
}

void IpoptApp::set_warm_start(bool warm) {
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
}

void IpoptApp::run(Ipopt::TNLP& tnlp, SolveResult& result) {
  Ipopt::ApplicationReturnStatus status;
  std::chrono::steady_clock::time_point t0, t1;
  {
    const std::lock_guard<std::mutex> lock(mumps_mutex());
    t0 = std::chrono::steady_clock::now();  // time inside the lock: the solve itself
    status = app_->OptimizeTNLP(&tnlp);
    t1 = std::chrono::steady_clock::now();
  }
  result.solve_time_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

  result.status = map_status(status);
  result.detail = status_name(status);
  if (status == Ipopt::Solved_To_Acceptable_Level)
    result.detail +=
        ": converged only to Ipopt's acceptable tolerances (acceptable_tol, "
        "acceptable_iter consecutive iterations), not to tol; check the residuals";
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
  if (Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
}

}  // namespace quadmpc::solvers::internal
