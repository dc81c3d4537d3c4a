#include "quadmpc/solvers/fault_injection.hpp"

#include <limits>

namespace quadmpc::solvers {

template <int NX>
BasicFaultInjectingSolver<NX>::BasicFaultInjectingSolver(std::unique_ptr<BasicQpSolver<NX>> inner,
                                                         const FaultInjectionConfig& config, std::uint64_t seed)
    : inner_(std::move(inner)), config_(config), rng_(seed) {}

template <int NX>
SolveResult BasicFaultInjectingSolver<NX>::solve(const ocp::BasicOcpQp<NX>& qp,
                                                 const ocp::BasicOcpSolution<NX>* warm_start,
                                                 ocp::BasicOcpSolution<NX>& solution) {
  // Two draws per solve whatever happens, so the fault pattern depends on the seed alone.
  const bool inject = rng_.uniform() < config_.fraction;
  const double which = rng_.uniform();
  if (!inject) return inner_->solve(qp, warm_start, solution);
  ++injected_;
  FaultMode mode = config_.mode;
  if (mode == FaultMode::kMixed) mode = which < 1.0 / 3 ? FaultMode::kFail : which < 2.0 / 3 ? FaultMode::kNan : FaultMode::kWrongSize;
  if (mode == FaultMode::kFail) {
    solution.resize_like(qp);
    SolveResult r;
    r.status = SolveStatus::kNumericalError;
    r.detail = "injected failure";
    return r;
  }
  SolveResult r = inner_->solve(qp, warm_start, solution);
  r.status = SolveStatus::kSolved;  // garbage that claims success
  if (mode == FaultMode::kNan) {
    r.detail = "injected NaN";
    if (!solution.u.empty()) solution.u[0].setConstant(std::numeric_limits<double>::quiet_NaN());
  } else {
    r.detail = "injected wrong size";
    if (!solution.u.empty()) solution.u.pop_back();
  }
  return r;
}

template class BasicFaultInjectingSolver<kPaperStates>;
template class BasicFaultInjectingSolver<kFullStates>;

}  // namespace quadmpc::solvers
