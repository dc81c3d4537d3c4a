// The backend registry (controller.solver -> QpSolver) and the status and error names.
#include "quadmpc/solvers/ipopt_solver.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/riccati_solver.hpp"

namespace quadmpc::solvers {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kIterationLimit: return "iteration_limit";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kNumericalError: return "numerical_error";
  }
  return "unknown";
}

std::string_view to_string(SolveError error) {
  switch (error) {
    case SolveError::kNone: return "none";
    case SolveError::kInvalidProblem: return "invalid_problem";
  }
  return "unknown";
}

std::unique_ptr<QpSolver> make_solver(SolverKind kind, const SolverSettings& settings) {
  switch (kind) {
    case SolverKind::kIpopt: return make_ipopt_solver(settings);
    case SolverKind::kRiccati: return make_riccati_solver(settings);
  }
  return nullptr;
}

}  // namespace quadmpc::solvers
