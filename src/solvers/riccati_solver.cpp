// The riccati backend behind the QpSolver interface (the algorithm is in riccati/).
#include "quadmpc/solvers/riccati_solver.hpp"

#include "solvers/riccati/ipm.hpp"

namespace quadmpc::solvers {
namespace {

class RiccatiSolver final : public QpSolver {
 public:
  RiccatiSolver(const SolverSettings& settings, const RiccatiOptions& options)
      : ipm_(settings, options) {}
  std::string_view name() const override { return "riccati"; }
  SolveResult solve(const ocp::OcpQp& qp, const ocp::OcpSolution* warm_start,
                    ocp::OcpSolution& solution) override {
    return ipm_.solve(qp, warm_start, solution);
  }

 private:
  riccati_internal::RiccatiIpm ipm_;
};

}  // namespace

std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings) {
  return make_riccati_solver(settings, RiccatiOptions{});
}

std::unique_ptr<QpSolver> make_riccati_solver(const SolverSettings& settings,
                                              const RiccatiOptions& options) {
  return std::make_unique<RiccatiSolver>(settings, options);
}

}  // namespace quadmpc::solvers
