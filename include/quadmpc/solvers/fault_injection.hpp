#pragma once
// Fault injection for tests of the control loop's failure handling: a solver decorator that makes
// a chosen fraction of solves fail or return garbage, deterministically from a seed.
#include <cstdint>
#include <memory>

#include "quadmpc/common/random.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "quadmpc/solvers/solver_config.hpp"

namespace quadmpc::solvers {

template <int NX>
class BasicFaultInjectingSolver : public BasicQpSolver<NX> {
 public:
  BasicFaultInjectingSolver(std::unique_ptr<BasicQpSolver<NX>> inner, const FaultInjectionConfig& config,
                            std::uint64_t seed);
  std::string_view name() const override { return "fault_injection"; }
  SolveResult solve(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>* warm_start,
                    ocp::BasicOcpSolution<NX>& solution) override;
  int injected() const { return injected_; }  ///< faults injected so far

 private:
  std::unique_ptr<BasicQpSolver<NX>> inner_;
  FaultInjectionConfig config_;
  Random rng_;
  int injected_ = 0;
};
using FaultInjectingSolver = BasicFaultInjectingSolver<kStates>;

}  // namespace quadmpc::solvers
