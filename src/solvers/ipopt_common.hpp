#pragma once
// Internal: what the Ipopt backends (the QP's, ipopt_solver.cpp, and the nonlinear MPC's NLP
// solver, ipopt_nlp.cpp) share: one IpoptApplication per solver object with the options both
// set, the warm-start options, the solve under the process-wide lock around everything that
// can reach MUMPS, and the outcome as a SolveResult.
#include <string>

#include <IpIpoptApplication.hpp>

#include "quadmpc/solvers/ipopt_solver.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/ipopt_tnlp.hpp"

namespace quadmpc::solvers::internal {

class IpoptApp {
 public:
  /// Sets the options both backends use: no console output at all unless settings.verbose
  /// (banner included), MUMPS, tol, max_iter, the mu strategy, fixed variables (u_lb == u_ub)
  /// as equality rows. The backend sets its own, then calls initialize().
  IpoptApp(const SolverSettings& settings, const IpoptOptions& options);
  /// Releases the application and its MUMPS instance under the lock.
  ~IpoptApp();
  IpoptApp(const IpoptApp&) = delete;
  IpoptApp& operator=(const IpoptApp&) = delete;

  Ipopt::SmartPtr<Ipopt::OptionsList> options() { return app_->Options(); }
  /// Initialize from an empty stream, so a stray ./ipopt.opt cannot change the options.
  void initialize();

  /// solve(result) on a new result. Only Ipopt's own exceptions are a solver outcome
  /// (OptimizeTNLP catches those of the callbacks itself and returns a status). The project's
  /// code on this path throws nothing of its own (bad data is SolveError::kInvalidProblem);
  /// anything else, std::bad_alloc included, is not a solve outcome and propagates.
  template <typename Solve>
  static SolveResult guarded(Solve&& solve) {
    SolveResult result;
    try {
      solve(result);
    } catch (const Ipopt::IpoptException& e) {
      result.status = SolveStatus::kNumericalError;
      result.detail = "Ipopt exception: " + e.Message();
    }
    return result;
  }

  /// Whether to go on and solve: not when `invalid` (what is wrong with the problem) is not
  /// empty, nor when Initialize failed; result then says so. Sizes solution like qp when qp
  /// has its stages.
  template <int NX>
  bool ready(const std::string& invalid, const ocp::BasicOcpQp<NX>& qp,
             ocp::BasicOcpSolution<NX>& solution, SolveResult& result) const {
    if (!invalid.empty()) {
      result.error = SolveError::kInvalidProblem;
      result.detail = invalid;
      if (qp.horizon >= 0 && static_cast<int>(qp.stages.size()) >= qp.horizon + 1)
        solution.resize_like(qp);
      return false;
    }
    solution.resize_like(qp);
    if (init_status_ != Ipopt::Solve_Succeeded) {
      result.status = SolveStatus::kNumericalError;
      result.detail = std::string("Ipopt Initialize failed: ") + status_name(init_status_);
      return false;
    }
    return true;
  }

  /// OptimizeTNLP on tnlp's problem (set_problem done), warm-started (warm_start_init_point,
  /// the IpoptOptions' mu_init and pushes) when it has a multiplier start: the status, its text
  /// then `note`, the iteration count and the time of the solve itself in result.
  template <int NX>
  void optimize(OcpTnlp<NX>& tnlp, const char* note, SolveResult& result) {
    set_warm_start(tnlp.has_multiplier_start());
    run(tnlp, result);
    result.detail += note;
    if (!tnlp.finalized()) {
      if (result.status == SolveStatus::kSolved) result.status = SolveStatus::kNumericalError;
      result.detail += " (no solution returned)";
    }
  }

 private:
  /// The enumerator's name ("Solve_Succeeded", ...).
  static const char* status_name(Ipopt::ApplicationReturnStatus s);
  void set_warm_start(bool warm);
  void run(Ipopt::TNLP& tnlp, SolveResult& result);

  IpoptOptions options_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::ApplicationReturnStatus init_status_ = Ipopt::Internal_Error;
};

}  // namespace quadmpc::solvers::internal
