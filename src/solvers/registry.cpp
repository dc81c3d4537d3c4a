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

template <int NX>
std::unique_ptr<BasicQpSolver<NX>> make_solver(SolverKind kind, const SolverSettings& settings) {
  switch (kind) {
    case SolverKind::kIpopt: return make_ipopt_solver<NX>(settings);
    case SolverKind::kRiccati: return make_riccati_solver<NX>(settings, RiccatiOptions{});
  }
  return nullptr;
}
bool runs_in_threads(SolverKind kind) {
  switch (kind) {
    case SolverKind::kIpopt: return false;
    case SolverKind::kRiccati: return true;
  }
  return false;
}

template std::unique_ptr<BasicQpSolver<kPaperStates>> make_solver(SolverKind, const SolverSettings&);
template std::unique_ptr<BasicQpSolver<kFullStates>> make_solver(SolverKind, const SolverSettings&);

}  // namespace quadmpc::solvers
