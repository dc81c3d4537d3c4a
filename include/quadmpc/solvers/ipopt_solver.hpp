#pragma once
// The Ipopt backend (interior point, sparse, MUMPS). Ipopt itself stays out of this header: the
// TNLP formulation lives in src/solvers/ipopt_tnlp.{hpp,cpp}.
#include <memory>

#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::solvers {

/// Ipopt-specific knobs, with the values measured to work best on the MPC problems.
struct IpoptOptions {
  double warm_mu_init = 1e-6;        ///< initial barrier parameter of a warm-started solve
  double warm_bound_push = 1e-8;     ///< warm_start_{bound,slack_bound,mult_bound}_push/frac
  bool mumps_scaling = false;        ///< MUMPS scaling (off: 15-25 % faster on these QPs)
  bool adaptive_mu = true;           ///< mu_strategy adaptive (fewer iterations here) or monotone
};

/// Ipopt on the sparse formulation: variables x_0..x_N, u_0..u_{N-1} and one slack per soft
/// general row; x_0 = x0 as equality rows (their multipliers give lam0); the terminal set as
/// a quadratic inequality. One IpoptApplication per solver object; a solver object must not be
/// used by two threads at once. Separate objects in separate threads are safe but do not run
/// in parallel: Debian's sequential MUMPS is not thread-safe (concurrent factorisations crash
/// the process), so every solve holds one process-wide lock. Parallel sweeps: use processes.
template <int NX = kStates>
std::unique_ptr<BasicQpSolver<NX>> make_ipopt_solver(const SolverSettings& settings,
                                                     const IpoptOptions& options = {});

}  // namespace quadmpc::solvers
