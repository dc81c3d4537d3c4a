// The Ipopt backend: one IpoptApplication and one TNLP per solver object, reused across solves.
#include "quadmpc/solvers/ipopt_solver.hpp"

#include <string>

#include "solvers/ipopt_common.hpp"
#include "solvers/ipopt_tnlp.hpp"

namespace quadmpc::solvers {

namespace {

template <int NX>
class IpoptSolver final : public BasicQpSolver<NX> {
 public:
  IpoptSolver(const SolverSettings& settings, const IpoptOptions& options)
      : settings_(settings), tnlp_(new internal::OcpTnlp<NX>), ipopt_(settings, options) {
    ipopt_.options()->SetStringValue("jac_c_constant", "yes");  // equalities are linear
    ipopt_.initialize();
  }

  std::string_view name() const override { return "ipopt"; }

  SolveResult solve(const ocp::BasicOcpQp<NX>& qp, const ocp::BasicOcpSolution<NX>* warm_start,
                    ocp::BasicOcpSolution<NX>& solution) override {
    return internal::IpoptApp::guarded([&](SolveResult& result) {
      if (!ipopt_.ready(ocp::validate(qp), qp, solution, result)) return;
      tnlp_->set_problem(qp, settings_.warm_start ? warm_start : nullptr, solution);
      // The quadratic terminal row makes the Hessian and the inequality Jacobian vary with x.
      const char* constant = qp.terminal.active ? "no" : "yes";
      ipopt_.options()->SetStringValue("hessian_constant", constant);
      ipopt_.options()->SetStringValue("jac_d_constant", constant);
      ipopt_.optimize(*tnlp_, "", result);
      result.objective = ocp::objective(qp, solution);
      result.residuals = ocp::kkt_residuals(qp, solution);
    });
  }

 private:
  SolverSettings settings_;
  Ipopt::SmartPtr<internal::OcpTnlp<NX>> tnlp_;
  internal::IpoptApp ipopt_;  // destroyed first: the TNLP outlives the application
};

}  // namespace

template <int NX>
std::unique_ptr<BasicQpSolver<NX>> make_ipopt_solver(const SolverSettings& settings,
                                                     const IpoptOptions& options) {
  return std::make_unique<IpoptSolver<NX>>(settings, options);
}
template std::unique_ptr<BasicQpSolver<kPaperStates>> make_ipopt_solver(const SolverSettings&,
                                                                       const IpoptOptions&);
template std::unique_ptr<BasicQpSolver<kFullStates>> make_ipopt_solver(const SolverSettings&,
                                                                      const IpoptOptions&);

}  // namespace quadmpc::solvers
