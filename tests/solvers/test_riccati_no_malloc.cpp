// Proof that the riccati backend does not allocate inside solve() after the first call at a
// given size: this executable replaces malloc (tests/support/count_mallocs.hpp: glibc lets a
// program interpose it, the real one is __libc_malloc) with a counting wrapper switched on only
// around the measured solves. Eigen's heap (aligned_malloc) and the C++ heap (operator new:
// std::vector growth, std::string, ...) both end in malloc, so one counter covers both layers,
// in the solver as the library builds it. Skipped under AddressSanitizer, which owns malloc.
#include <Eigen/Core>

#include <numeric>
#include <vector>

#include "solvers/riccati/ipm.hpp"

#include <gtest/gtest.h>

#include "solvers/test_riccati_problems.hpp"
#include "support/count_mallocs.hpp"

namespace quadmpc::solvers {
namespace {

#if QUADMPC_COUNT_MALLOC
/// Every constraint kind: hard and soft rows, bounds, input equalities, terminal set.
ocp::OcpQp full_problem(int N) {
  riccati_test::HoverOptions o;
  o.horizon = N;
  o.halfplanes = 10;
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  for (int k = 0; k <= N; ++k) {
    ocp::Stage& st = qp.stages[k];
    for (int i = 0; i < st.num_general(); i += 2) st.soft(i) = 1e3;
    if (k < N) {
      st.resize_equality(1);
      st.E.row(0) << 1, -1, 1, -1;
    }
  }
  return qp;
}

TEST(RiccatiNoMalloc, TheCounterSeesEigenAndTheCppHeap) {
  long eigen = 0, cpp = 0;
  {
    CountMallocs counter;
    Eigen::MatrixXd m(64, 64);
    m.setZero();
    eigen = counter.count();
    std::vector<double> v(100, 1.0);
    cpp = counter.count() - eigen;
    EXPECT_EQ(m.sum() + std::accumulate(v.begin(), v.end(), 0.0), 100.0);
  }
  EXPECT_GE(eigen, 1);
  EXPECT_GE(cpp, 1);
}

TEST(RiccatiNoMalloc, SecondSolveAllocatesNothing) {
  SolverSettings settings;
  settings.tolerance = 1e-9;
  riccati_internal::RiccatiIpm ipm(settings, RiccatiOptions{});
  const ocp::OcpQp qp = full_problem(30);
  ocp::OcpSolution sol, warm;
  ASSERT_TRUE(ipm.solve(qp, nullptr, sol).ok());  // first call: workspace sized here
  warm = sol;
  ocp::OcpQp next = qp;
  next.x0 = sol.x[1];
  const ocp::OcpQp smaller = full_problem(12);
  ocp::OcpSolution sol_small;
  ASSERT_TRUE(ipm.solve(smaller, nullptr, sol_small).ok());  // sizes sol_small
  SolveResult cold, warmed, small;
  long allocations = 0;
  {
    CountMallocs counter;
    cold = ipm.solve(next, nullptr, sol);
    warmed = ipm.solve(next, &warm, sol);
    small = ipm.solve(smaller, nullptr, sol_small);  // a smaller horizon reuses the workspace
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(cold.ok()) << cold.detail;
  EXPECT_TRUE(warmed.ok()) << warmed.detail;
  EXPECT_TRUE(small.ok()) << small.detail;
}

TEST(RiccatiNoMalloc, LibrarySolverSecondSolveAllocatesNothing) {
  SolverSettings settings;
  settings.tolerance = 1e-9;
  auto solver = make_riccati_solver(settings);
  const ocp::OcpQp qp = full_problem(30);
  ocp::OcpSolution sol;
  ASSERT_TRUE(solver->solve(qp, nullptr, sol).ok());
  const ocp::OcpSolution warm = sol;
  SolveResult result;
  long allocations = 0;
  {
    CountMallocs counter;
    result = solver->solve(qp, &warm, sol);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(result.ok()) << result.detail;
}
#else
TEST(RiccatiNoMalloc, SecondSolveAllocatesNothing) {
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer";
}
#endif

}  // namespace
}  // namespace quadmpc::solvers
