// The shared QP library through the Ipopt backend: status, KKT residuals, each example's
// defining property, and the unconstrained examples against LQR.
#include <gtest/gtest.h>

#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/qp_examples.hpp"

namespace quadmpc::solvers {
namespace {

// Ipopt's own tol is 1e-8 on the scaled problem; measured residuals are below 1e-9 * scale on
// this library. 1e-6 relative leaves room for MUMPS' pivoting without hiding a wrong sign
// (a sign error shows up as O(scale)).
constexpr double kRelativeKktTol = 1e-6;
constexpr double kLqrTol = 1e-6;

class IpoptLibrary : public ::testing::TestWithParam<test::QpExample> {};

TEST_P(IpoptLibrary, SolvesWithSmallKktResiduals) {
  const test::QpExample& ex = GetParam();
  SolverSettings settings;
  settings.tolerance = 1e-9;
  auto solver = make_solver(SolverKind::kIpopt, settings);
  ASSERT_NE(solver, nullptr);
  ocp::OcpSolution sol;
  SolveResult result;
  ASSERT_NO_THROW(result = solver->solve(ex.qp, nullptr, sol));
  const double scale = test::residual_scale(ex.qp, sol);
  RecordProperty("iterations", result.iterations);
  if (ex.expected_status != SolveStatus::kSolved) {
    EXPECT_NE(result.status, SolveStatus::kSolved) << result.detail;
    EXPECT_EQ(result.status, ex.expected_status) << "Ipopt said: " << result.detail;
    return;
  }
  ASSERT_EQ(result.status, SolveStatus::kSolved) << result.detail;
  EXPECT_EQ(result.detail, "Solve_Succeeded");
  const ocp::KktResiduals r = ocp::kkt_residuals(ex.qp, sol);
  EXPECT_LE(r.stationarity, kRelativeKktTol * scale);
  EXPECT_LE(r.primal, kRelativeKktTol * scale);
  EXPECT_LE(r.dual, kRelativeKktTol * scale);
  EXPECT_LE(r.complementarity, kRelativeKktTol * scale);
  EXPECT_DOUBLE_EQ(result.residuals.max(), r.max());
  EXPECT_NEAR(result.objective, ocp::objective(ex.qp, sol), 1e-12 * (1 + std::abs(result.objective)));
  if (ex.check) {
    EXPECT_EQ(ex.check(ex.qp, sol), "");
  }
  if (ex.unconstrained) {
    const test::LqrReference lqr = test::lqr_reference(ex.qp);
    for (int k = 0; k < ex.qp.horizon; ++k) {
      EXPECT_LT((sol.u[k] - lqr.u[k]).lpNorm<Eigen::Infinity>(), kLqrTol) << "k = " << k;
      EXPECT_LT((sol.x[k + 1] - lqr.x[k + 1]).lpNorm<Eigen::Infinity>(), kLqrTol) << "k = " << k;
    }
    // The first input is the LQR feedback (plus its feedforward for affine problems).
    if (ex.qp.stages[0].r.isZero() && ex.qp.stages[0].q.isZero() && ex.qp.stages[1].q.isZero()) {
      EXPECT_LT((sol.u[0] + lqr.K[0] * ex.qp.x0).lpNorm<Eigen::Infinity>(), kLqrTol);
    }
  }
  std::printf("  %-42s iters %3d  %7.2f ms  kkt %.1e (scale %.1e)\n", ex.name.c_str(),
              result.iterations, result.solve_time_ms, r.max(), scale);
}

INSTANTIATE_TEST_SUITE_P(AllExamples, IpoptLibrary, ::testing::ValuesIn(test::all_qp_examples()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace quadmpc::solvers
