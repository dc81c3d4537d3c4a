// Ranks: matrices of known rank, controllable and uncontrollable pairs (including one the
// Krylov matrix test gets wrong), and the Hautus test on the paper-shaped augmented model.
#include <gtest/gtest.h>

#include <stdexcept>

#include "design_test_systems.hpp"
#include "quadmpc/design/rank.hpp"

namespace quadmpc::design {
namespace {

const Eigen::MatrixXd kI10 = Eigen::MatrixXd::Identity(kStates, kStates);

TEST(Rank, KnownRankProducts) {
  Random rng(3);
  for (int r = 0; r <= 5; ++r) {
    const Eigen::MatrixXd M = test::normal_matrix(rng, 7, r) * test::normal_matrix(rng, r, 6);
    EXPECT_EQ(numerical_rank(M), r) << "r = " << r;
  }
  EXPECT_EQ(numerical_rank(Eigen::MatrixXd(0, 3)), 0);
  EXPECT_EQ(numerical_rank(Eigen::MatrixXd::Zero(3, 3)), 0);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3, 3);
  D.diagonal() << 1.0, 1e-6, 1e-12;
  EXPECT_EQ(numerical_rank(D), 2);
  EXPECT_EQ(numerical_rank(D, 1e-13), 3);
}

TEST(ControllabilityRank, SmallExamples) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1.0, 0.1, 0.0, 1.0;
  B << 0.0, 1.0;
  EXPECT_EQ(controllability_rank(A, B), 2);  // force drives velocity drives position
  B << 1.0, 0.0;
  EXPECT_EQ(controllability_rank(A, B), 1);  // pushing position never reaches velocity
  // A repeated eigenvalue with a diagonal A needs as many inputs as its multiplicity.
  EXPECT_EQ(controllability_rank(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1)), 1);
  EXPECT_EQ(controllability_rank(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2)), 2);
}

TEST(ControllabilityRank, HoverModelIsControllable) {
  StateMatrix A;
  InputMatrix B;
  test::hover_euler(A, B);
  EXPECT_EQ(controllability_rank(A, B), kStates);
  test::hover_zoh(A, B);
  EXPECT_EQ(controllability_rank(A, B), kStates);
  // Without the roll torque (Euler B: only vz, phidot, thetadot rows are non-zero) the y
  // channel y, vy, phi, phidot cannot be reached.
  test::hover_euler(A, B);
  InputMatrix B_no_roll = B;
  B_no_roll.row(state_index::kPhiDot).setZero();
  EXPECT_EQ(controllability_rank(A, B_no_roll), kStates - 4);
}

TEST(ControllabilityRank, HiddenUncontrollableBlockInRandomCoordinates) {
  Random rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    // [[A11, A12], [0, A22]], [B1; 0] with a controllable 6-state part, then rotated.
    Eigen::MatrixXd Ab = test::normal_matrix(rng, kStates, kStates);
    Ab.bottomLeftCorner(4, 6).setZero();
    Eigen::MatrixXd Bb = Eigen::MatrixXd::Zero(kStates, 2);
    Bb.topRows(6) = test::normal_matrix(rng, 6, 2);
    const Eigen::MatrixXd T = test::random_orthogonal(rng, kStates);
    const Eigen::MatrixXd A = T * Ab * T.transpose(), B = T * Bb;
    EXPECT_EQ(controllability_rank(A, B), 6) << "trial " << trial;
    EXPECT_EQ(observability_rank(A.transpose(), B.transpose()), 6);
  }
}

TEST(ControllabilityRank, StaircaseBeatsKrylovOnBadlyScaledChain) {
  // A chain of 10 integrators with gain 20 per link: the Krylov matrix is diag(20^k),
  // singular values over ~12 decades, and looks rank deficient at rtol 1e-9; the staircase
  // sees a well-conditioned input block (singular value 20) at every step.
  const int n = 10;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 1);
  for (int i = 0; i + 1 < n; ++i) A(i + 1, i) = 20.0;
  B(0) = 1.0;
  Eigen::MatrixXd krylov(n, n);
  Eigen::MatrixXd col = B;
  for (int k = 0; k < n; ++k) {
    krylov.col(k) = col;
    col = A * col;
  }
  EXPECT_LT(numerical_rank(krylov), n);
  EXPECT_EQ(controllability_rank(A, B), n);
}

TEST(ObservabilityRank, HoverModelOutputs) {
  StateMatrix A;
  InputMatrix B;
  test::hover_euler(A, B);
  EXPECT_EQ(observability_rank(A, kI10), kStates);
  EXPECT_EQ(observability_rank(A, kI10.topRows(3)), kStates);  // positions only suffice
  EXPECT_EQ(observability_rank(A, kI10.middleRows(3, 7)), kStates - 3);  // never see position
}

TEST(HautusRank, PaperAugmentedModelIsObservable) {
  StateMatrix A;
  InputMatrix B;
  test::hover_euler(A, B);
  const DisturbanceMatrix Bd = test::wind_input();
  EXPECT_EQ(hautus_observability_rank(A, Bd, kI10, Eigen::MatrixXd::Zero(kStates, 3)), kAugmented);
  test::hover_zoh(A, B);
  EXPECT_EQ(hautus_observability_rank(A, Bd, kI10, Eigen::MatrixXd::Zero(kStates, 3)), kAugmented);
}

TEST(HautusRank, WindIndistinguishableFromTiltWhenOnlyPositionIsMeasured) {
  // With y = position, (A, C) is observable, but a constant horizontal wind a_x is matched
  // by a steady pitch theta = -a_x / g on the unmeasured attitude integrators: rank 13 - 2.
  StateMatrix A;
  InputMatrix B;
  test::hover_euler(A, B);
  const DisturbanceMatrix Bd = test::wind_input();
  const Eigen::MatrixXd C = kI10.topRows(3);
  ASSERT_EQ(observability_rank(A, C), kStates);
  EXPECT_EQ(hautus_observability_rank(A, Bd, C, Eigen::MatrixXd::Zero(3, 3)), kAugmented - 2);
  // The same two directions with tilt measured are distinguishable again.
  Eigen::MatrixXd C_tilt(5, kStates);
  C_tilt << kI10.topRows(3), kI10.middleRows(state_index::kPhi, 2);
  EXPECT_EQ(hautus_observability_rank(A, Bd, C_tilt, Eigen::MatrixXd::Zero(5, 3)), kAugmented);
}

TEST(HautusRank, DuplicatedDisturbanceDirectionLosesRank) {
  StateMatrix A;
  InputMatrix B;
  test::hover_euler(A, B);
  Eigen::MatrixXd Bd = test::wind_input();
  Bd.col(2) = Bd.col(0);  // two disturbances on vx: their split is unobservable
  EXPECT_EQ(hautus_observability_rank(A, Bd, kI10, Eigen::MatrixXd::Zero(kStates, 3)), kAugmented - 1);
}

TEST(Rank, BadShapesThrow) {
  EXPECT_THROW(controllability_rank(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(3, 1)),
               std::invalid_argument);
  EXPECT_THROW(hautus_observability_rank(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1),
                                         Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Ones(2, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::design
