// Dense QP solver: closed-form cases (unconstrained, equality-only via the KKT system, box
// projection), random feasible QPs checked by their KKT conditions, infeasibility, edge cases.
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "quadmpc/common/random.hpp"
#include "quadmpc/target/dense_qp.hpp"

namespace quadmpc::target {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::MatrixXd random_matrix(Random& rng, int rows, int cols) {
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = rng.normal();
  return M;
}

Eigen::VectorXd random_vector(Random& rng, int n) { return random_matrix(rng, n, 1); }

// KKT conditions of a returned solution, independent of the solver's own residuals.
void expect_kkt(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A,
                const Eigen::VectorXd& b, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                const DenseQpResult& res, double tol) {
  ASSERT_EQ(res.status, QpStatus::kSolved);
  const Eigen::VectorXd z = res.z;
  const Eigen::VectorXd y = res.y;
  const Eigen::VectorXd w = res.bound_multipliers;
  if (A.rows() > 0) {
    EXPECT_LE((A * z - b).cwiseAbs().maxCoeff(), tol);
  }
  EXPECT_LE((H * z + f - A.transpose() * y - w).cwiseAbs().maxCoeff(), tol);
  for (int i = 0; i < z.size(); ++i) {
    EXPECT_GE(z(i), lb(i) - tol);
    EXPECT_LE(z(i), ub(i) + tol);
    if (w(i) > tol) {
      EXPECT_NEAR(z(i), lb(i), tol) << "lower active, i " << i;
    }
    if (w(i) < -tol) {
      EXPECT_NEAR(z(i), ub(i), tol) << "upper active, i " << i;
    }
  }
  EXPECT_NEAR(res.objective, 0.5 * z.dot(H * z) + f.dot(z), 1e-9 * (1 + std::abs(res.objective)));
}

TEST(DenseQp, UnconstrainedMatchesNewtonStep) {
  Random rng(1);
  const int n = 7;
  const Eigen::MatrixXd G = random_matrix(rng, n, n);
  const Eigen::MatrixXd H = G * G.transpose() + Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd f = random_vector(rng, n);
  DenseQpSolver solver;
  const DenseQpResult& res = solver.solve(H, f, Eigen::MatrixXd(0, n), Eigen::VectorXd(0),
                                          Eigen::VectorXd::Constant(n, -kInf),
                                          Eigen::VectorXd::Constant(n, kInf));
  ASSERT_EQ(res.status, QpStatus::kSolved);
  const Eigen::VectorXd z_ref = H.ldlt().solve(-f);
  EXPECT_LE((Eigen::VectorXd(res.z) - z_ref).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DenseQp, EqualityOnlyMatchesKktLinearSystem) {
  Random rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 4 + trial % 12, m = 1 + trial % 4;
    const Eigen::MatrixXd G = random_matrix(rng, n, n - 2);  // PSD, rank n - 2
    const Eigen::MatrixXd H = G * G.transpose();
    const Eigen::VectorXd f = random_vector(rng, n);
    const Eigen::MatrixXd A = random_matrix(rng, m, n);
    const Eigen::VectorXd b = random_vector(rng, m);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K << H, A.transpose(), A, Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd rhs(n + m);
    rhs << -f, b;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + m) continue;  // not unique: skip (rare)
    const Eigen::VectorXd sol = lu.solve(rhs);
    DenseQpSolver solver;
    const DenseQpResult& res = solver.solve(H, f, A, b, Eigen::VectorXd::Constant(n, -kInf),
                                            Eigen::VectorXd::Constant(n, kInf));
    ASSERT_EQ(res.status, QpStatus::kSolved) << "trial " << trial;
    const double scale = 1.0 + sol.cwiseAbs().maxCoeff();
    EXPECT_LE((Eigen::VectorXd(res.z) - sol.head(n)).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_LE((Eigen::VectorXd(res.y) + sol.tail(m)).cwiseAbs().maxCoeff(), 1e-9 * scale);
  }
}

TEST(DenseQp, BoxProjectionClosedForm) {
  // min 1/2 |z - c|^2 s.t. lb <= z <= ub: z = clip(c), multipliers z - c.
  Random rng(3);
  const int n = 10;
  Eigen::VectorXd c = 3.0 * random_vector(rng, n);
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -1.0), ub = Eigen::VectorXd::Constant(n, 1.0);
  lb(0) = -kInf;  // one-sided and free variables too
  ub(1) = kInf;
  lb(2) = -kInf;
  ub(2) = kInf;
  c(0) = 5.0;
  c(1) = -5.0;
  DenseQpSolver solver;
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  const DenseQpResult& res =
      solver.solve(H, -c, Eigen::MatrixXd(0, n), Eigen::VectorXd(0), lb, ub);
  ASSERT_EQ(res.status, QpStatus::kSolved);
  EXPECT_TRUE(res.polished);
  const Eigen::VectorXd z_ref = c.cwiseMax(lb).cwiseMin(ub);
  EXPECT_LE((Eigen::VectorXd(res.z) - z_ref).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((Eigen::VectorXd(res.bound_multipliers) - (z_ref - c)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(res.z(0), 1.0);   // exactly at the bound after polishing
  EXPECT_EQ(res.z(1), -1.0);
}

TEST(DenseQp, BoundActiveWithEquality) {
  // min z1^2 + z2^2 s.t. z1 + z2 = 2, z1 <= 0.5: z = (0.5, 1.5), y = 3, w1 = 1 - 3 = -2.
  Eigen::MatrixXd H = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2);
  Eigen::MatrixXd A(1, 2);
  A << 1, 1;
  Eigen::VectorXd b(1);
  b << 2;
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(2, -kInf), ub(2);
  ub << 0.5, kInf;
  DenseQpSolver solver;
  const DenseQpResult& res = solver.solve(H, f, A, b, lb, ub);
  ASSERT_EQ(res.status, QpStatus::kSolved);
  EXPECT_NEAR(res.z(0), 0.5, 1e-14);
  EXPECT_NEAR(res.z(1), 1.5, 1e-14);
  EXPECT_NEAR(res.y(0), 3.0, 1e-12);
  EXPECT_NEAR(res.bound_multipliers(0), -2.0, 1e-12);
  EXPECT_NEAR(res.bound_multipliers(1), 0.0, 1e-12);
}

TEST(DenseQp, RandomFeasibleQpsSatisfyKkt) {
  Random rng(4);
  int polished = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 19;  // up to 20 variables
    const int m = trial % std::min(n, 8);
    const int rank = trial % 3 == 0 ? std::max(1, n / 2) : n;  // PSD cases too
    const Eigen::MatrixXd G = random_matrix(rng, n, rank);
    const Eigen::MatrixXd H = G * G.transpose() + (trial % 5 == 0 ? 0.0 : 1e-3) *
                                                      Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd f = 3.0 * random_vector(rng, n);
    Eigen::VectorXd lb(n), ub(n), z0(n);
    for (int i = 0; i < n; ++i) {
      const double lo = rng.uniform(-2.0, 0.0), hi = rng.uniform(0.0, 2.0);
      const double kind = rng.uniform();
      lb(i) = kind < 0.1 ? -kInf : lo;
      ub(i) = kind > 0.9 ? kInf : hi;
      z0(i) = rng.uniform(lo, hi);  // strictly feasible point
    }
    if (rank < n) {  // bounded problem: keep every variable boxed when H is singular
      lb = lb.cwiseMax(-2.0);
      ub = ub.cwiseMin(2.0);
    }
    const Eigen::MatrixXd A = random_matrix(rng, m, n);
    const Eigen::VectorXd b = A * z0;
    DenseQpSolver solver;
    const DenseQpResult& res = solver.solve(H, f, A, b, lb, ub);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(H, f, A, b, lb, ub, res, 1e-7);
    polished += res.polished ? 1 : 0;
  }
  EXPECT_GT(polished, 250);
}

TEST(DenseQp, WarmActiveSetGivesTheSameAnswersAsTheInteriorPointMethod) {
  // A slowly drifting sequence of QPs (the target selector's use: the same matrices, the
  // linear term moving a little each step), solved by one object with warm_active_set (which
  // reuses the last active set when its KKT point checks) and by one without. Same answers;
  // most solves take the shortcut; when the active set changes the IPM takes over.
  Random rng(11);
  const int n = 12, m = 4;
  const Eigen::MatrixXd G = random_matrix(rng, n, n);
  const Eigen::MatrixXd H = G * G.transpose() + 1e-2 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd A = random_matrix(rng, m, n);
  const Eigen::VectorXd b = A * Eigen::VectorXd::Constant(n, 0.1);
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -1.0), ub = Eigen::VectorXd::Constant(n, 1.0);
  Eigen::VectorXd f = 3.0 * random_vector(rng, n);
  const Eigen::VectorXd drift = random_vector(rng, n);
  DenseQpSettings cold_settings;
  cold_settings.warm_active_set = false;
  DenseQpSolver warm, cold(cold_settings);
  int shortcut = 0, active_changes = 0, active_steps = 0;
  for (int step = 0; step < 200; ++step) {
    f += 0.2 * drift;
    const DenseQpResult& rw = warm.solve(H, f, A, b, lb, ub);
    SCOPED_TRACE("step " + std::to_string(step));
    expect_kkt(H, f, A, b, lb, ub, rw, 1e-8);
    const DenseQpResult& rc = cold.solve(H, f, A, b, lb, ub);
    ASSERT_EQ(rc.status, QpStatus::kSolved);
    EXPECT_FALSE(rc.from_active_set);
    EXPECT_LE((rw.z - rc.z).cwiseAbs().maxCoeff(), 1e-8);
    if (rw.from_active_set) {
      ++shortcut;
      EXPECT_EQ(rw.iterations, 0);
    }
    int active = 0;
    for (int i = 0; i < n; ++i) active += rw.bound_multipliers(i) != 0.0;
    active_steps += active > 0;
    active_changes += !rw.from_active_set && step > 0;
  }
  std::printf("  200 drifting QPs: %d with an active bound, %d by the previous active set, %d by the IPM\n",
              active_steps, shortcut, 200 - shortcut);
  EXPECT_GT(active_steps, 50);     // bounds do bind along the way
  EXPECT_GT(shortcut, 100);        // most steps keep the previous active set
  EXPECT_GT(active_changes, 2);    // and the active set does change
}

TEST(DenseQp, LinearProgramAtVertex) {
  // H = 0: min -z1 - 2 z2 s.t. z1 + z2 = 1, 0 <= z <= 1: z = (0, 1). Degenerate (three active
  // constraints in two variables, multipliers not unique), so the polish may decline and the
  // interior-point accuracy is what is guaranteed.
  const Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 2);
  Eigen::VectorXd f(2);
  f << -1, -2;
  Eigen::MatrixXd A(1, 2);
  A << 1, 1;
  DenseQpSolver solver;
  const DenseQpResult& res = solver.solve(H, f, A, Eigen::VectorXd::Ones(1),
                                          Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2));
  ASSERT_EQ(res.status, QpStatus::kSolved);
  EXPECT_NEAR(res.z(0), 0.0, 1e-9);
  EXPECT_NEAR(res.z(1), 1.0, 1e-9);
  expect_kkt(H, f, A, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2),
             res, 1e-8);
}

TEST(DenseQp, FixedVariables) {
  // z2 fixed at 0.7 through lb == ub.
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd f = Eigen::VectorXd::Constant(3, -1.0);
  Eigen::MatrixXd A(1, 3);
  A << 1, 1, 1;
  Eigen::VectorXd b(1);
  b << 2.0;
  Eigen::VectorXd lb(3), ub(3);
  lb << -kInf, 0.7, -kInf;
  ub << kInf, 0.7, kInf;
  DenseQpSolver solver;
  const DenseQpResult& res = solver.solve(H, f, A, b, lb, ub);
  ASSERT_EQ(res.status, QpStatus::kSolved);
  EXPECT_EQ(res.z(1), 0.7);
  EXPECT_NEAR(res.z(0), 0.65, 1e-12);
  EXPECT_NEAR(res.z(2), 0.65, 1e-12);
  expect_kkt(H, f, A, b, lb, ub, res, 1e-10);
}

TEST(DenseQp, DetectsInfeasibility) {
  DenseQpSolver solver;
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd f = Eigen::VectorXd::Zero(2);
  // z1 + z2 = 5 with 0 <= z <= 1.
  Eigen::MatrixXd A(1, 2);
  A << 1, 1;
  Eigen::VectorXd b(1);
  b << 5.0;
  EXPECT_EQ(solver.solve(H, f, A, b, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)).status,
            QpStatus::kInfeasible);
  // Inconsistent equalities z1 = 1, z1 = 2 (no bounds).
  Eigen::MatrixXd A2(2, 2);
  A2 << 1, 0, 1, 0;
  Eigen::VectorXd b2(2);
  b2 << 1.0, 2.0;
  const QpStatus s2 = solver.solve(H, f, A2, b2, Eigen::VectorXd::Constant(2, -kInf),
                                   Eigen::VectorXd::Constant(2, kInf)).status;
  EXPECT_NE(s2, QpStatus::kSolved);
  // lb > ub.
  EXPECT_EQ(solver.solve(H, f, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0),
                         Eigen::VectorXd::Ones(2), Eigen::VectorXd::Zero(2)).status,
            QpStatus::kInfeasible);
  // A pinned equality system outside the box, as in the target selector with strong wind.
  Eigen::MatrixXd A3 = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd b3(2);
  b3 << 0.3, -0.7;
  EXPECT_EQ(solver.solve(Eigen::MatrixXd::Zero(2, 2), f, A3, b3, Eigen::VectorXd::Constant(2, -0.5),
                         Eigen::VectorXd::Constant(2, 0.5)).status,
            QpStatus::kInfeasible);
  // The same solver object still solves a feasible problem afterwards.
  b3 << 0.3, -0.4;
  const DenseQpResult& ok = solver.solve(Eigen::MatrixXd::Zero(2, 2), f, A3, b3,
                                         Eigen::VectorXd::Constant(2, -0.5),
                                         Eigen::VectorXd::Constant(2, 0.5));
  ASSERT_EQ(ok.status, QpStatus::kSolved);
  EXPECT_NEAR(ok.z(1), -0.4, 1e-14);
}

TEST(DenseQp, InvalidInput) {
  DenseQpSolver solver;
  const int big = kQpMaxVariables + 1;
  EXPECT_EQ(solver.solve(Eigen::MatrixXd::Identity(big, big), Eigen::VectorXd::Zero(big),
                         Eigen::MatrixXd(0, big), Eigen::VectorXd(0),
                         Eigen::VectorXd::Zero(big), Eigen::VectorXd::Ones(big)).status,
            QpStatus::kInvalid);
  EXPECT_EQ(solver.solve(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(3),
                         Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), Eigen::VectorXd::Zero(2),
                         Eigen::VectorXd::Ones(2)).status,
            QpStatus::kInvalid);
  Eigen::VectorXd f_nan = Eigen::VectorXd::Zero(2);
  f_nan(0) = std::nan("");
  EXPECT_EQ(solver.solve(Eigen::MatrixXd::Identity(2, 2), f_nan, Eigen::MatrixXd(0, 2),
                         Eigen::VectorXd(0), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2))
                .status,
            QpStatus::kInvalid);
}

}  // namespace
}  // namespace quadmpc::target
