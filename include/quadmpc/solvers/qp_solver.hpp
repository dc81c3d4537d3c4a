#pragma once
// The solver plug-in interface: every backend takes the same OcpQp and returns one result type.
#include <memory>
#include <string>
#include <string_view>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/solver_config.hpp"

namespace quadmpc::solvers {

/// How the solve ended (an outcome the control loop handles, never an exception).
enum class SolveStatus {
  kSolved,          ///< converged to the tolerance
  kIterationLimit,  ///< stopped at max_iterations (solution may be usable, not trusted)
  kInfeasible,      ///< hard constraints cannot hold
  kNumericalError,  ///< factorisation failed, NaN, or the backend reported trouble
};
std::string_view to_string(SolveStatus status);

/// Whether the call itself failed, before any solve: kept apart from how a solve ended (as OSQP
/// keeps its error codes apart from its solver status). Not an exception either: the control
/// loop handles it like any failed solve.
enum class SolveError {
  kNone,            ///< the call ran; status says how the solve ended
  kInvalidProblem,  ///< ill-formed data (ocp::validate failed): nothing was solved
};
std::string_view to_string(SolveError error);

struct SolverSettings {
  int max_iterations = 100;
  double tolerance = 1e-8;  ///< on the KKT residuals
  bool warm_start = true;   ///< use the warm start passed to solve() when there is one
  bool verbose = false;
};

/// What one solve() call returns.
struct SolveResult {
  SolveError error = SolveError::kNone;  ///< not kNone: nothing was solved, status is the default
  SolveStatus status = SolveStatus::kNumericalError;
  int iterations = 0;
  double objective = 0.0;
  double solve_time_ms = 0.0;    ///< wall time inside solve() [ms]
  ocp::KktResiduals residuals;   ///< computed by ocp::kkt_residuals on the returned solution
  std::string detail;            ///< backend-specific status text (or what is ill-formed)
  bool ok() const { return error == SolveError::kNone && status == SolveStatus::kSolved; }
};

/// A QP backend for the model with NX states.
template <int NX>
class BasicQpSolver {
 public:
  virtual ~BasicQpSolver() = default;
  virtual std::string_view name() const = 0;
  /// Solves qp. warm_start (may be null) is a primal-dual guess of the same sizes; solution is
  /// resized and filled (primal and dual) whatever the status.
  virtual SolveResult solve(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>* warm_start,
                            ocp::BasicOcpSolution<NX>& solution) = 0;
  /// Sizes (and touches) the workspace for QPs of up to `horizon` stages before the first
  /// solve, so that solve does not pay for it (a backend without one ignores it).
  virtual void reserve(int horizon) { (void)horizon; }
};
using QpSolver = BasicQpSolver<kStates>;

/// Registry: the backend for controller.solver.
template <int NX = kStates>
std::unique_ptr<BasicQpSolver<NX>> make_solver(SolverKind kind, const SolverSettings& settings);

/// Whether solver objects of this backend may solve at the same time in threads of one process,
/// each object used by one thread: riccati yes (all its state is its own workspace); ipopt no
/// (Debian's sequential MUMPS is not thread-safe, see ipopt_solver.hpp). `quadmpc sweep` flies
/// the runs of a backend that cannot in child processes.
bool runs_in_threads(SolverKind kind);

}  // namespace quadmpc::solvers
