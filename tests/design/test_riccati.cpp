// DARE: residual, structure (P symmetric PD, A - BK Schur stable), an independent oracle
// (the Riccati difference equation iterated to convergence) and a closed-form scalar case.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "design_test_systems.hpp"
#include "quadmpc/design/riccati.hpp"
#include "quadmpc/design/spectrum.hpp"

namespace quadmpc::design {
namespace {

double min_eigenvalue(const Eigen::MatrixXd& S) {
  return design::symmetric_eigenvalues(S).minCoeff();
}

void expect_valid_solution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                           const Eigen::MatrixXd& P, const Eigen::MatrixXd& K) {
  EXPECT_LT(dare_residual(A, B, Q, R, P), 1e-10);
  EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);  // symmetrised
  EXPECT_GT(min_eigenvalue(P), 0.0);
  EXPECT_LT(spectral_radius(A - B * K), 1.0);
  // K from its definition, independently of the library's solve.
  const Eigen::MatrixXd S = R + B.transpose() * P * B;
  const Eigen::MatrixXd K_ref = S.inverse() * B.transpose() * P * A;
  EXPECT_LT((K - K_ref).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, K_ref.cwiseAbs().maxCoeff()));
}

TEST(Dare, ScalarClosedForm) {
  // p = a^2 p - a^2 b^2 p^2 / (r + b^2 p) + q  <=>  b^2 p^2 + (r(1 - a^2) - q b^2) p - q r = 0.
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.3;
  const double beta = r * (1.0 - a * a) - q * b * b;
  const double p = (-beta + std::sqrt(beta * beta + 4.0 * b * b * q * r)) / (2.0 * b * b);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, a), B = Eigen::MatrixXd::Constant(1, 1, b);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Constant(1, 1, q), R = Eigen::MatrixXd::Constant(1, 1, r);
  const DareResultXd res = solve_dare(A, B, Q, R);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_NEAR(res.P(0, 0), p, 1e-12 * p);
  EXPECT_NEAR(res.K(0, 0), a * b * p / (r + b * b * p), 1e-12);
  EXPECT_LT(std::abs(a - b * res.K(0, 0)), 1.0);
}

TEST(Dare, DoubleIntegrator) {
  const double dt = 0.1;
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, dt, 0, 1;
  B << 0.5 * dt * dt, dt;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const DareResultXd res = solve_dare(A, B, Q, R);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_LT(res.residual, 1e-10);
  expect_valid_solution(A, B, Q, R, res.P, res.K);
  int iterations = 0;
  const Eigen::MatrixXd P_ref = test::riccati_fixed_point(A, B, Q, R, 1e-15, 200000, &iterations);
  EXPECT_LT((res.P - P_ref).cwiseAbs().maxCoeff() / P_ref.cwiseAbs().maxCoeff(), 1e-8)
      << "fixed point after " << iterations << " iterations";
}

TEST(Dare, RandomStabilisableTenByFour) {
  Random rng(20240611);
  for (int trial = 0; trial < 5; ++trial) {
    // Open-loop unstable (spectral radius 1.3) random system; a random B is controllable
    // with probability one.
    Eigen::MatrixXd A = test::normal_matrix(rng, kStates, kStates);
    A *= 1.3 / spectral_radius(A);
    const Eigen::MatrixXd B = test::normal_matrix(rng, kStates, kInputs);
    const Eigen::MatrixXd G = test::normal_matrix(rng, kStates, kStates);
    const Eigen::MatrixXd H = test::normal_matrix(rng, kInputs, kInputs);
    const Eigen::MatrixXd Q = G * G.transpose() / kStates + 0.1 * Eigen::MatrixXd::Identity(kStates, kStates);
    const Eigen::MatrixXd R = H * H.transpose() / kInputs + 0.1 * Eigen::MatrixXd::Identity(kInputs, kInputs);
    const DareResult res = solve_dare(StateMatrix(A), InputMatrix(B), StateMatrix(Q), InputWeightMatrix(R));
    ASSERT_TRUE(res.ok) << "trial " << trial << ": " << res.error;
    EXPECT_LT(res.residual, 1e-10);
    EXPECT_LT(res.closed_loop_spectral_radius, 1.0);
    expect_valid_solution(A, B, Q, R, res.P, res.K);
    int iterations = 0;
    const Eigen::MatrixXd P_ref = test::riccati_fixed_point(A, B, Q, R, 1e-15, 200000, &iterations);
    EXPECT_LT((res.P - P_ref).cwiseAbs().maxCoeff() / P_ref.cwiseAbs().maxCoeff(), 1e-8)
        << "trial " << trial << ", fixed point after " << iterations << " iterations";
  }
}

TEST(Dare, HoverModelPaperWeights) {
  // Q = I, R = 0.02 I (docs/model.md) on both discretisations of the hover model.
  for (const bool zoh : {false, true}) {
    StateMatrix A;
    InputMatrix B;
    if (zoh) test::hover_zoh(A, B); else test::hover_euler(A, B);
    const StateMatrix Q = StateMatrix::Identity();
    const InputWeightMatrix R = 0.02 * InputWeightMatrix::Identity();
    const DareResult res = solve_dare(A, B, Q, R);
    ASSERT_TRUE(res.ok) << (zoh ? "zoh: " : "euler: ") << res.error;
    EXPECT_LT(res.residual, 1e-10);
    expect_valid_solution(A, B, Q, R, res.P, res.K);
    int iterations = 0;
    const Eigen::MatrixXd P_ref = test::riccati_fixed_point(A, B, Q, R, 1e-15, 200000, &iterations);
    EXPECT_LT((res.P - P_ref).cwiseAbs().maxCoeff() / P_ref.cwiseAbs().maxCoeff(), 1e-8)
        << "fixed point after " << iterations << " iterations";
  }
}

TEST(Dare, NotStabilisableIsAStatus) {
  // Mode 2 is unstable and not reachable from u.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 2.0, 0.0, 0.0, 0.5;
  B << 0.0, 1.0;
  const DareResultXd res =
      solve_dare(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_FALSE(res.ok);
  EXPECT_FALSE(res.error.empty());
}

TEST(Dare, BadInputThrows) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THROW(solve_dare(A, Eigen::MatrixXd::Ones(3, 1), Q, R), std::invalid_argument);
  EXPECT_THROW(solve_dare(A, B, Eigen::MatrixXd::Identity(3, 3), R), std::invalid_argument);
  EXPECT_THROW(solve_dare(A, B, Q, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
  EXPECT_THROW(solve_dare(A, B, Q, Eigen::MatrixXd::Constant(1, 1, -1.0)), std::invalid_argument);
  Eigen::MatrixXd Q_asym = Q;
  Q_asym(0, 1) = 0.5;
  EXPECT_THROW(solve_dare(A, B, Q_asym, R), std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::design
