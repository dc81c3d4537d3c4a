// The riccati backend behind the QpSolver interface (the algorithm is in riccati/). Compiled
// once per model size with the method (QUADMPC_RICCATI_NX, see riccati/settings.hpp): each
// compilation defines make_riccati_solver<QUADMPC_RICCATI_NX>; the paper one also the plain
// overloads.
#include "quadmpc/solvers/riccati_solver.hpp"

#include "solvers/riccati/ipm.hpp"

namespace quadmpc::solvers {
namespace {

class RiccatiSolver final : public BasicQpSolver<QUADMPC_RICCATI_NS::kNx> {
 public:
  RiccatiSolver(const SolverSettings& settings, const RiccatiOptions& options)
      : ipm_(settings, options) {}
  std::string_view name() const override { return "riccati"; }
  SolveResult solve(const QUADMPC_RICCATI_NS::OcpQp& qp, const QUADMPC_RICCATI_NS::OcpSolution* warm_start,
                    QUADMPC_RICCATI_NS::OcpSolution& solution) override {
    return ipm_.solve(qp, warm_start, solution);
  }
  void reserve(int horizon) override { ipm_.reserve(horizon); }

 private:
  QUADMPC_RICCATI_NS::RiccatiIpm ipm_;
};

}  // namespace

template <>
std::unique_ptr<BasicQpSolver<QUADMPC_RICCATI_NS::kNx>> make_riccati_solver<QUADMPC_RICCATI_NS::kNx>(
    const SolverSettings& settings, const RiccatiOptions& options) {
  return std::make_unique<RiccatiSolver>(settings, options);
}

#if QUADMPC_RICCATI_NX == 10
std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings) {
  return make_riccati_solver<kStates>(settings, RiccatiOptions{});
}

std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings,
                                              const RiccatiOptions& options) {
  return make_riccati_solver<kStates>(settings, options);
}
#endif

}  // namespace quadmpc::solvers
