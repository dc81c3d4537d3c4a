// The shared QP library (qp_examples.hpp) through every backend, one parametrised test: status,
// KKT residuals, each example's defining property, the unconstrained examples against LQR, and
// for riccati agreement with Ipopt (the reference) on the first input and the objective. Each
// backend brings its own tolerances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <tuple>

#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/kkt_expect.hpp"
#include "solvers/qp_examples.hpp"

namespace quadmpc::solvers {
namespace {

/// A backend and the tolerances its library test holds it to.
struct Backend {
  const char* name;       ///< QpSolver::name() and the test name's prefix
  SolverKind kind;
  double tolerance;       ///< SolverSettings::tolerance of the solve
  double kkt_tol;         ///< KKT residuals <= kkt_tol * test::residual_scale
  double lqr_tol;         ///< unconstrained: |u - u_lqr|, |x - x_lqr| and |u_0 + K_0 x0|
  const char* detail;     ///< the detail of a solved result ("" = not checked)
  bool against_ipopt;     ///< compare u_0 and the objective with an Ipopt solve
};

/// gtest prints the name, not the bytes.
void PrintTo(const Backend& b, std::ostream* os) { *os << b.name; }

// Ipopt: its own tol is 1e-8 on the scaled problem; measured residuals are below 1e-9 * scale
// on this library. 1e-6 relative leaves room for MUMPS' pivoting without hiding a wrong sign
// (a sign error shows up as O(scale)).
// riccati: its tolerance is relative to the cost gradients and multipliers (like
// test::residual_scale); 1e-8 is the default of SolverSettings and what the loop uses.
const Backend kBackends[] = {
    {"ipopt", SolverKind::kIpopt, 1e-9, 1e-6, 1e-6, "Solve_Succeeded", false},
    {"riccati", SolverKind::kRiccati, 1e-8, 1e-7, 1e-8, "", true},
};
constexpr double kIpoptReferenceTol = 1e-10;  // the reference of against_ipopt
constexpr double kAgreementTol = 1e-5;        // u_0 (relative to |u_0| >= 1) and objective

using LibraryCase = std::tuple<Backend, test::QpExample>;
class BackendLibrary : public ::testing::TestWithParam<LibraryCase> {};

TEST_P(BackendLibrary, SolvesWithSmallKktResiduals) {
  const auto& [backend, ex] = GetParam();
  SolverSettings settings;
  settings.tolerance = backend.tolerance;
  auto solver = make_solver(backend.kind, settings);
  ASSERT_NE(solver, nullptr);
  EXPECT_EQ(solver->name(), backend.name);
  ocp::OcpSolution sol;
  SolveResult result;
  ASSERT_NO_THROW(result = solver->solve(ex.qp, nullptr, sol));
  RecordProperty("iterations", result.iterations);
  EXPECT_EQ(result.error, SolveError::kNone) << result.detail;
  if (ex.expected_status != SolveStatus::kSolved) {
    EXPECT_NE(result.status, SolveStatus::kSolved) << result.detail;
    EXPECT_EQ(result.status, ex.expected_status) << backend.name << " said: " << result.detail;
    return;
  }
  ASSERT_EQ(result.status, SolveStatus::kSolved) << result.detail;
  if (*backend.detail != '\0') {
    EXPECT_EQ(result.detail, backend.detail);
  }
  test::expect_kkt(ex.qp, sol, result, backend.kkt_tol);
  if (ex.check) {
    EXPECT_EQ(ex.check(ex.qp, sol), "");
  }
  if (ex.unconstrained) {
    const test::LqrReference lqr = test::lqr_reference(ex.qp);
    const double tol = backend.lqr_tol;
    for (int k = 0; k < ex.qp.horizon; ++k) {
      EXPECT_LT((sol.u[k] - lqr.u[k]).lpNorm<Eigen::Infinity>(), tol) << "k = " << k;
      EXPECT_LT((sol.x[k + 1] - lqr.x[k + 1]).lpNorm<Eigen::Infinity>(), tol) << "k = " << k;
    }
    // The first input is the LQR feedback (plus its feedforward for affine problems).
    if (ex.qp.stages[0].r.isZero() && ex.qp.stages[0].q.isZero() && ex.qp.stages[1].q.isZero()) {
      EXPECT_LT((sol.u[0] + lqr.K[0] * ex.qp.x0).lpNorm<Eigen::Infinity>(), tol);
    }
  }
  std::printf("  %-8s %-40s %3d it %8.3f ms  kkt %.1e (scale %.1e)\n", backend.name,
              ex.name.c_str(), result.iterations, result.solve_time_ms,
              ocp::kkt_residuals(ex.qp, sol).max(), test::residual_scale(ex.qp, sol));
  if (!backend.against_ipopt) return;

  SolverSettings ipopt_settings;
  ipopt_settings.tolerance = kIpoptReferenceTol;
  auto ipopt = make_solver(SolverKind::kIpopt, ipopt_settings);
  ASSERT_NE(ipopt, nullptr);
  ocp::OcpSolution ref;
  const SolveResult ref_result = ipopt->solve(ex.qp, nullptr, ref);
  if (ref_result.status != SolveStatus::kSolved) {
    GTEST_SKIP() << "no Ipopt reference: " << ref_result.detail;
  }
  const double u_scale = std::max(1.0, ref.u[0].lpNorm<Eigen::Infinity>());
  EXPECT_LE((sol.u[0] - ref.u[0]).lpNorm<Eigen::Infinity>(), kAgreementTol * u_scale)
      << backend.name << " u0 " << sol.u[0].transpose() << "\nipopt u0 " << ref.u[0].transpose();
  EXPECT_NEAR(result.objective, ref_result.objective,
              kAgreementTol * (1 + std::abs(ref_result.objective)));
}

INSTANTIATE_TEST_SUITE_P(AllExamples, BackendLibrary,
                         ::testing::Combine(::testing::ValuesIn(kBackends),
                                            ::testing::ValuesIn(test::all_qp_examples())),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).name) + "_" +
                                  std::get<1>(info.param).name;
                         });

}  // namespace
}  // namespace quadmpc::solvers
