#pragma once
// The KKT check the backend tests apply to a returned solution (gtest assertions).
#include <gtest/gtest.h>

#include <cmath>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/solvers/qp_solver.hpp"
#include "solvers/qp_examples.hpp"

namespace quadmpc::solvers::test {

/// Every KKT residual of sol within rel_tol * residual_scale(qp, sol), and the residuals and
/// objective that result reports are those of sol.
inline void expect_kkt(const ocp::OcpQp& qp, const ocp::OcpSolution& sol, const SolveResult& result,
                       double rel_tol) {
  const double scale = residual_scale(qp, sol);
  const ocp::KktResiduals r = ocp::kkt_residuals(qp, sol);
  EXPECT_LE(r.stationarity, rel_tol * scale);
  EXPECT_LE(r.primal, rel_tol * scale);
  EXPECT_LE(r.dual, rel_tol * scale);
  EXPECT_LE(r.complementarity, rel_tol * scale);
  EXPECT_DOUBLE_EQ(result.residuals.max(), r.max());
  EXPECT_NEAR(result.objective, ocp::objective(qp, sol), 1e-12 * (1 + std::abs(result.objective)));
}

}  // namespace quadmpc::solvers::test
