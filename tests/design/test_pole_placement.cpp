// Pole placement: achieved eig(A - L C) against the requested spectrum (distinct, complex,
// repeated), the paper's 13-state observer, and the observer error rollout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <complex>
#include <stdexcept>
#include <vector>

#include "design_test_systems.hpp"
#include "quadmpc/design/pole_placement.hpp"

namespace quadmpc::design {
namespace {

using Complex = std::complex<double>;

const std::vector<Complex> kPaperObserverPoles = {-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3,
                                                  0.3,  0.6,  0.6,  -0.05, -0.05, -0.05};

/// ||prod_i (M - lambda_i I)|| relative to prod_i (||M|| + |lambda_i|): zero (to rounding)
/// iff the minimal polynomial of M divides prod (z - lambda_i). Unlike computed eigenvalues
/// it is not degraded by Jordan blocks, so it checks repeated values to near eps.
double annihilation_residual(const Eigen::MatrixXd& M, const std::vector<Complex>& lambdas) {
  const auto n = M.rows();
  Eigen::MatrixXcd prod = Eigen::MatrixXcd::Identity(n, n);
  const Eigen::MatrixXcd Mc = M.cast<Complex>();
  double scale = 1.0;
  for (const Complex& l : lambdas) {
    prod = prod * (Mc - l * Eigen::MatrixXcd::Identity(n, n));
    scale *= M.norm() + std::abs(l);
  }
  return prod.norm() / scale;
}

/// The paper-shaped augmented observer model: Euler hover model, wind on the velocities.
void paper_augmented(Eigen::MatrixXd& A_aug, Eigen::MatrixXd& C_aug) {
  StateMatrix A;
  InputMatrix B;
  test::hover_euler(A, B);
  test::augment(A, test::wind_input(), Eigen::MatrixXd::Identity(kStates, kStates),
                Eigen::MatrixXd::Zero(kStates, kDisturbances), A_aug, C_aug);
}

TEST(PlaceObserver, DistinctRealSingleOutput) {
  Eigen::MatrixXd A(3, 3), C(1, 3);
  A << 1.0, 0.1, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0, 1.0;
  C << 1.0, 0.0, 0.0;
  const std::vector<Complex> desired = {0.5, 0.2, -0.3};
  const PlacementResult res = place_observer(A, C, desired);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(res.L.rows(), 3);
  EXPECT_EQ(res.L.cols(), 1);
  EXPECT_LT(res.max_eigenvalue_error, 1e-10);
  for (std::size_t i = 0; i < desired.size(); ++i) EXPECT_LT(std::abs(res.achieved[i] - desired[i]), 1e-10);
}

TEST(PlaceObserver, ComplexPairsTwoOutputs) {
  Random rng(7);
  const Eigen::MatrixXd A = test::normal_matrix(rng, 5, 5);
  const Eigen::MatrixXd C = test::normal_matrix(rng, 2, 5);
  // Conjugates deliberately not adjacent: the library must reorder for SLICOT.
  const std::vector<Complex> desired = {{0.5, 0.3}, 0.2, {-0.1, 0.4}, {0.5, -0.3}, {-0.1, -0.4}};
  const PlacementResult res = place_observer(A, C, desired);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_LT(res.max_eigenvalue_error, 1e-9);
  EXPECT_LT(annihilation_residual(A - res.L * C, desired), 1e-12);
}

TEST(PlaceObserver, RepeatedBeyondOutputCount) {
  // Triple eigenvalue with a single output: the closed loop must be one Jordan block, the
  // computed eigenvalues are accurate only to ~eps^(1/3).
  Eigen::MatrixXd A(3, 3), C(1, 3);
  A << 1.0, 0.1, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0, 1.0;
  C << 1.0, 0.0, 0.0;
  const std::vector<Complex> desired = {0.2, 0.2, 0.2};
  const PlacementResult res = place_observer(A, C, desired);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_GT(res.max_eigenvalue_error, 1e-7);  // honestly reported: ~eps^(1/3)
  EXPECT_LT(res.max_eigenvalue_error, 1e-4);
  EXPECT_LT(res.max_cluster_mean_error, 1e-12);  // the cluster mean is well conditioned
  EXPECT_LT(annihilation_residual(A - res.L * C, desired), 1e-13);
  const Eigen::MatrixXd Acl = A - res.L * C;
  EXPECT_NEAR(Acl.trace(), 0.6, 1e-12);
  EXPECT_NEAR(Acl.determinant(), 0.008, 1e-12);
}

TEST(PlaceObserver, PaperThirteenStateObserver) {
  Eigen::MatrixXd A_aug, C_aug;
  paper_augmented(A_aug, C_aug);
  ASSERT_EQ(A_aug.rows(), kAugmented);
  ASSERT_EQ(C_aug.rows(), kStates);
  const PlacementResult res = place_observer(A_aug, C_aug, kPaperObserverPoles);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(res.L.rows(), kAugmented);
  EXPECT_EQ(res.L.cols(), kStates);
  EXPECT_LT(res.max_eigenvalue_error, 1e-5);
  EXPECT_LT(res.max_cluster_mean_error, 1e-10);
  const Eigen::MatrixXd Acl = A_aug - res.L * C_aug;
  EXPECT_LT(annihilation_residual(Acl, kPaperObserverPoles), 1e-12);
  double trace = 0.0;
  for (const Complex& l : kPaperObserverPoles) trace += l.real();
  EXPECT_NEAR(Acl.trace(), trace, 1e-12);
  auto g = [](double v) { char buf[32]; std::snprintf(buf, sizeof buf, "%.3g", v); return std::string(buf); };
  RecordProperty("max_eigenvalue_error", g(res.max_eigenvalue_error));
  RecordProperty("max_cluster_mean_error", g(res.max_cluster_mean_error));
  RecordProperty("gain_norm", g(res.L.norm()));
  RecordProperty("warning", res.warning);
}

TEST(PlaceObserver, ErrorRolloutDecaysAsPredicted) {
  Eigen::MatrixXd A_aug, C_aug;
  paper_augmented(A_aug, C_aug);
  const PlacementResult res = place_observer(A_aug, C_aug, kPaperObserverPoles);
  ASSERT_TRUE(res.ok) << res.error;
  const Eigen::MatrixXd Acl = A_aug - res.L * C_aug;

  // Observer error e+ = (A - L C) e for the estimate xhat+ = A xhat + L (y - C xhat),
  // simulated on the true model x+ = A x (no input needed: it cancels in the error).
  Random rng(11);
  Eigen::VectorXd x = test::normal_matrix(rng, kAugmented, 1);
  Eigen::VectorXd xhat = Eigen::VectorXd::Zero(kAugmented);
  std::vector<Eigen::VectorXd> errors;
  for (int k = 0; k <= 60; ++k) {
    errors.push_back(x - xhat);
    const Eigen::VectorXd y = C_aug * x;
    xhat = A_aug * xhat + res.L * (y - C_aug * xhat);
    x = A_aug * x;
  }
  for (int k = 0; k < 60; ++k)
    EXPECT_LT((errors[k + 1] - Acl * errors[k]).norm(), 1e-12 * (1.0 + errors[k].norm()));

  // Prediction 1 (Cayley-Hamilton): with chi(z) = prod (z - lambda_i) = sum c_j z^j,
  // sum_j c_j e_{k+j} = 0 for every k: the rollout obeys the designed recurrence.
  Eigen::VectorXcd coeffs = Eigen::VectorXcd::Zero(kAugmented + 1);  // lowest degree first
  coeffs(0) = 1.0;
  for (const Complex& l : kPaperObserverPoles) {
    Eigen::VectorXcd next = Eigen::VectorXcd::Zero(kAugmented + 1);
    for (int j = 0; j < kAugmented; ++j) {
      next(j + 1) += coeffs(j);
      next(j) -= l * coeffs(j);
    }
    coeffs = next;
  }
  const double e0 = errors[0].norm();
  for (int k = 0; k + kAugmented < 30; ++k) {
    Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(kAugmented);
    for (int j = 0; j <= kAugmented; ++j) sum += coeffs(j) * errors[k + j].cast<Complex>();
    EXPECT_LT(sum.norm(), 1e-9 * e0) << "k = " << k;
  }
  // Prediction 2: the slowest mode is 0.6 (a pair), so after 60 steps the error is of
  // order 60 * 0.6^60 ~ 3e-12 of the initial one, times the eigenvector conditioning.
  EXPECT_LT(errors[60].norm(), 1e-8 * e0);
  EXPECT_GT(errors[60].norm(), 0.0);
}

TEST(PlaceObserver, UnobservableModeIsAStatus) {
  // Second state is unobservable and stays at 0.9 whatever L is.
  Eigen::MatrixXd A(2, 2), C(1, 2);
  A << 0.5, 0.0, 0.0, 0.9;
  C << 1.0, 0.0;
  const PlacementResult res = place_observer(A, C, {0.1, 0.2});
  EXPECT_FALSE(res.ok);
  EXPECT_NE(res.error.find("unobservable"), std::string::npos) << res.error;
}

TEST(PlaceObserver, BadInputThrows) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), C = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THROW(place_observer(A, C, {0.1}), std::invalid_argument);
  EXPECT_THROW(place_observer(A, C, {Complex(0.1, 0.2), Complex(0.1, 0.3)}), std::invalid_argument);
  EXPECT_THROW(place_observer(A, Eigen::MatrixXd::Ones(1, 3), {0.1, 0.2}), std::invalid_argument);
}

TEST(PlaceStateFeedback, HoverModelZoh) {
  StateMatrix A;
  InputMatrix B;
  test::hover_zoh(A, B);
  const std::vector<Complex> desired = {0.9, 0.9, 0.8, 0.8, {0.7, 0.1}, {0.7, -0.1}, 0.6, 0.5, 0.5, 0.4};
  const StateFeedbackResult res = place_state_feedback(A, B, desired);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(res.F.rows(), kInputs);
  EXPECT_EQ(res.F.cols(), kStates);
  EXPECT_LT(res.max_eigenvalue_error, 1e-5);
  EXPECT_LT(annihilation_residual(Eigen::MatrixXd(A) - Eigen::MatrixXd(B) * res.F, desired), 1e-12);
}

TEST(MatchEigenvalues, PairsNearestAndReportsWorst) {
  const std::vector<Complex> desired = {0.1, 0.1, {0.5, 0.2}, {0.5, -0.2}};
  const std::vector<Complex> computed = {{0.5, -0.2 + 1e-3}, 0.1 + 2e-3, {0.5, 0.2}, 0.1 - 1e-3};
  std::vector<Complex> matched;
  const double worst = match_eigenvalues(desired, computed, &matched);
  EXPECT_NEAR(worst, 2e-3, 1e-15);
  EXPECT_EQ(matched[2], computed[2]);
  EXPECT_EQ(matched[3], computed[0]);
}

}  // namespace
}  // namespace quadmpc::design
