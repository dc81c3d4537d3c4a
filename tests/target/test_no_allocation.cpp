// select(), DenseQpSolver::solve() and TerminalLevelTable::level() must not allocate: this executable replaces malloc (glibc
// lets a program interpose it; the real one is __libc_malloc) with a counting wrapper that is
// switched on only around the calls under test. Skipped under AddressSanitizer, which owns
// malloc itself.
#include <cstdlib>

#include <gtest/gtest.h>

#include "quadmpc/design/terminal_set.hpp"
#include "quadmpc/target/target_selector.hpp"
#include "support/count_mallocs.hpp"

namespace quadmpc::target {
namespace {

TEST(NoAllocation, TerminalLevelDoesNotAllocate) {
#if !QUADMPC_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer";
#else
  const Eigen::MatrixXd P = 2.0 * Eigen::MatrixXd::Identity(kStates, kStates);
  GainMatrix K = GainMatrix::Zero();
  K(0, 6) = 0.3;
  K(1, 7) = -0.2;
  design::TerminalLevelTable table(P, K, 0.5, InputVector::Constant(-1.0), InputVector::Constant(1.0),
                                   {{Eigen::Vector2d(1.0, 0.0), -2.0}, {Eigen::Vector2d(0.0, 1.0), -3.0}});
  StateVector s_r = StateVector::Zero();
  double sum = 0.0;
  {
    CountMallocs counter;
    for (int i = 0; i < 100; ++i) {
      s_r(0) = 0.01 * i;
      sum += table.level(s_r, InputVector::Zero()).c_max;
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_GT(sum, 0.0);
#endif
}

TEST(NoAllocation, SelectDoesNotAllocate) {
#if !QUADMPC_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer";
#else
  {  // The counter itself works.
    CountMallocs counter;
    void* volatile p = std::malloc(16);
    EXPECT_EQ(counter.count(), 1);
    std::free(p);
  }
  // Euler hover model (see test_target_selector.cpp), filled minimally.
  SteadyStateModel model;
  const double m = 0.468, L = 0.225, I = 4.856e-3, g = 9.81, dt = 0.1;
  model.A.setIdentity();
  model.A(0, 3) = model.A(1, 4) = model.A(2, 5) = dt;
  model.A(3, 7) = g * dt;
  model.A(4, 6) = -g * dt;
  model.A(6, 8) = model.A(7, 9) = dt;
  model.B.row(5).setConstant(dt / m);
  model.B(8, 1) = L / I * dt;
  model.B(8, 3) = -L / I * dt;
  model.B(9, 2) = L / I * dt;
  model.B(9, 0) = -L / I * dt;
  model.Bd.middleRows<3>(3) = dt * Matrix3::Identity();
  TargetBounds bounds;
  bounds.x_lb(6) = bounds.x_lb(7) = -0.5;
  bounds.x_ub(6) = bounds.x_ub(7) = 0.5;
  bounds.u_lb.setConstant(-m * g / 4);
  bounds.u_ub.setConstant(m * g / 4);
  Eigen::MatrixXd E(1, 4);
  E << 1, -1, 1, -1;
  TargetSelector selector;
  selector.configure(model, bounds, E);
  const Vector3 r(1.0, 2.0, 3.0);
  TargetResult exact, best;
  long count = 0;
  {
    CountMallocs counter;
    exact = selector.select(r, DisturbanceVector(1.0, -0.5, 0.2));  // exact path
    best = selector.select(r, DisturbanceVector(6.0, 0.0, 0.0));    // fallback path
    count = counter.count();
  }
  EXPECT_EQ(exact.status, TargetStatus::kExact);
  EXPECT_EQ(best.status, TargetStatus::kBestEffort);
  EXPECT_EQ(count, 0);
#endif
}

}  // namespace
}  // namespace quadmpc::target
