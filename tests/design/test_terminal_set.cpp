// Terminal level: c_max against sampling of the ellipsoid boundary and the analytic
// maximiser of the binding row; the builder's rows against their definitions.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "design_test_systems.hpp"
#include "quadmpc/common/random.hpp"
#include "quadmpc/design/riccati.hpp"
#include "quadmpc/design/spectrum.hpp"
#include "quadmpc/design/terminal_set.hpp"

namespace quadmpc::design {
namespace {

/// Largest violation max_i (a_i'e - b_i) over rows, and which row attains it.
double worst_violation(const std::vector<DeviationConstraint>& rows, const Eigen::VectorXd& e,
                       int* which = nullptr) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double v = rows[i].a.dot(e) - rows[i].b;
    if (v > worst) {
      worst = v;
      if (which) *which = static_cast<int>(i);
    }
  }
  return worst;
}

/// Samples the boundary {e'Pe = c} as e = sqrt(c) P^-1/2 z / |z|, z normal, and checks
/// every row there; then checks that at 1.01 c the analytic maximiser of the binding row
/// e* = sqrt(c) P^-1 a / sqrt(a'P^-1 a) violates that row.
void check_level(const Eigen::MatrixXd& P, const std::vector<DeviationConstraint>& rows,
                 const TerminalLevel& level, Random& rng, int samples) {
  ASSERT_GT(level.c_max, 0.0);
  ASSERT_GE(level.binding_index, 0);
  const design::SymmetricEigen eig = design::symmetric_eigen(P);
  const Eigen::MatrixXd P_inv_sqrt =
      eig.vectors * eig.values.cwiseSqrt().cwiseInverse().asDiagonal() * eig.vectors.transpose();
  const double sqrt_c = std::sqrt(level.c_max);
  double scale = 1.0;
  for (const auto& r : rows) scale = std::max(scale, std::abs(r.b));
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd z = test::normal_matrix(rng, P.rows(), 1);
    const Eigen::VectorXd e = sqrt_c * P_inv_sqrt * z / z.norm();
    ASSERT_NEAR(e.dot(P * e), level.c_max, 1e-9 * level.c_max);
    ASSERT_LE(worst_violation(rows, e), 1e-9 * scale) << "sample " << s;
  }
  // The maximiser of every row at c_max stays inside its constraint (tight for the binder).
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::VectorXd Pa = P.ldlt().solve(rows[i].a);
    const double q = rows[i].a.dot(Pa);
    if (q <= 0.0) continue;
    const Eigen::VectorXd e_star = sqrt_c * Pa / std::sqrt(q);
    EXPECT_LE(rows[i].a.dot(e_star) - rows[i].b, 1e-9 * scale) << rows[i].name;
  }
  const auto& bind = rows[level.binding_index];
  EXPECT_EQ(level.binding, bind.name);
  const Eigen::VectorXd Pa = P.ldlt().solve(bind.a);
  const Eigen::VectorXd e_star = std::sqrt(1.01 * level.c_max) * Pa / std::sqrt(bind.a.dot(Pa));
  EXPECT_NEAR(e_star.dot(P * e_star), 1.01 * level.c_max, 1e-9 * level.c_max);
  int which = -1;
  EXPECT_GT(worst_violation(rows, e_star, &which), 0.0);
  EXPECT_GT(bind.a.dot(e_star) - bind.b, 0.0);
  EXPECT_EQ(which, level.binding_index) << rows[which].name;
}

TEST(TerminalLevel, HandComputedTwoRows) {
  // P = diag(1, 4): max x on {x^2 + 4 y^2 <= c} is sqrt(c), max y is sqrt(c)/2.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2, 2);
  P.diagonal() << 1.0, 4.0;
  std::vector<DeviationConstraint> rows = {
      {Eigen::Vector2d(1.0, 0.0), 0.3, "x<=0.3"},   // c <= 0.09
      {Eigen::Vector2d(0.0, 1.0), 0.1, "y<=0.1"},   // c <= 0.04
      {Eigen::Vector2d(0.0, 0.0), 0.0, "0<=0"}};    // never binds
  const TerminalLevel level = largest_terminal_level(P, rows);
  EXPECT_NEAR(level.c_max, 0.04, 1e-15);
  EXPECT_EQ(level.binding, "y<=0.1");
  EXPECT_EQ(level.binding_index, 1);
  Random rng(1);
  check_level(P, rows, level, rng, 2000);
}

TEST(TerminalLevel, RandomEllipsoidSampledCheck) {
  Random rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd G = test::normal_matrix(rng, kStates, kStates);
    const Eigen::MatrixXd P = G * G.transpose() + 0.5 * Eigen::MatrixXd::Identity(kStates, kStates);
    std::vector<DeviationConstraint> rows;
    for (int i = 0; i < 30; ++i)
      rows.push_back({test::normal_matrix(rng, kStates, 1), 0.05 + rng.uniform(), "row " + std::to_string(i)});
    const TerminalLevel level = largest_terminal_level(P, rows);
    // Independent evaluation of the formula by an explicit inverse.
    const Eigen::MatrixXd P_inv = P.inverse();
    double c_ref = std::numeric_limits<double>::infinity();
    for (const auto& r : rows) c_ref = std::min(c_ref, r.b * r.b / r.a.dot(P_inv * r.a));
    EXPECT_NEAR(level.c_max, c_ref, 1e-10 * c_ref);
    check_level(P, rows, level, rng, 5000);
  }
}

TEST(TerminalLevel, TargetViolatingAConstraintGivesZero) {
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(2, 2);
  const std::vector<DeviationConstraint> rows = {{Eigen::Vector2d(1.0, 0.0), 0.5, "a"},
                                                 {Eigen::Vector2d(0.0, 1.0), -0.1, "b"},
                                                 {Eigen::Vector2d(1.0, 1.0), -0.2, "c"}};
  const TerminalLevel level = largest_terminal_level(P, rows);
  EXPECT_EQ(level.c_max, 0.0);
  EXPECT_EQ(level.binding, "c");  // the most violated
  EXPECT_EQ(level.binding_index, 2);
}

TEST(TerminalLevel, NoRowsIsUnbounded) {
  const TerminalLevel level = largest_terminal_level(Eigen::MatrixXd::Identity(3, 3), {});
  EXPECT_TRUE(std::isinf(level.c_max));
  EXPECT_EQ(level.binding_index, -1);
}

TEST(TerminalLevel, BadInputThrows) {
  Eigen::MatrixXd not_pd = Eigen::MatrixXd::Identity(2, 2);
  not_pd(1, 1) = -1.0;
  EXPECT_THROW(largest_terminal_level(not_pd, {}), std::invalid_argument);
  EXPECT_THROW(largest_terminal_level(Eigen::MatrixXd::Identity(2, 2),
                                      {{Eigen::Vector3d(1.0, 0.0, 0.0), 1.0, "wrong size"}}),
               std::invalid_argument);
}

TEST(TerminalConstraints, RowsMatchTheirDefinitions) {
  Random rng(9);
  StateVector s_r = StateVector::Zero();
  s_r << 3.0, -1.0, 1.5, 0, 0, 0, 0.05, -0.1, 0, 0;
  InputVector u_r(0.1, -0.2, 0.05, 0.0);
  const GainMatrix K = test::normal_matrix(rng, kInputs, kStates);
  const double max_tilt = 0.5;
  const double u_max = test::kMass * test::kGravity / 4.0;
  const InputVector u_lb = InputVector::Constant(-u_max), u_ub = InputVector::Constant(u_max);
  const std::vector<PositionHalfplane> halfplanes = {{Eigen::Vector2d(1.0, 0.0), 2.0},
                                                     {Eigen::Vector2d(0.6, 0.8), -5.0}};
  const auto rows = terminal_constraints(s_r, u_r, K, max_tilt, u_lb, u_ub, halfplanes);
  ASSERT_EQ(rows.size(), 4u + 8u + 2u);
  EXPECT_EQ(rows[0].name, "phi<=max_tilt");
  EXPECT_EQ(rows[1].name, "phi>=-max_tilt");
  EXPECT_EQ(rows[2].name, "theta<=max_tilt");
  EXPECT_EQ(rows[3].name, "theta>=-max_tilt");
  EXPECT_EQ(rows[4].name, "u1<=upper");
  EXPECT_EQ(rows[7].name, "u2>=lower");
  EXPECT_EQ(rows[12].name, "halfplane 0");
  EXPECT_EQ(rows[13].name, "halfplane 1");
  EXPECT_DOUBLE_EQ(rows[0].b, 0.5 - 0.05);
  EXPECT_DOUBLE_EQ(rows[3].b, 0.5 - 0.1);
  EXPECT_DOUBLE_EQ(rows[12].b, 1.0);                   // x_r - 2
  EXPECT_DOUBLE_EQ(rows[13].b, 0.6 * 3.0 - 0.8 + 5.0);  // n'p_r - offset

  // Each row, evaluated on random deviations, agrees with the constraint it encodes.
  for (int s = 0; s < 100; ++s) {
    const StateVector e = test::normal_matrix(rng, kStates, 1);
    const StateVector x = s_r + e;
    const InputVector u = u_r - K * e;
    const double tol = 1e-12 * (1.0 + e.norm() * (1.0 + K.norm()));
    EXPECT_NEAR(rows[0].a.dot(e) - rows[0].b, x(6) - max_tilt, tol);
    EXPECT_NEAR(rows[1].a.dot(e) - rows[1].b, -x(6) - max_tilt, tol);
    EXPECT_NEAR(rows[2].a.dot(e) - rows[2].b, x(7) - max_tilt, tol);
    EXPECT_NEAR(rows[3].a.dot(e) - rows[3].b, -x(7) - max_tilt, tol);
    for (int i = 0; i < kInputs; ++i) {
      EXPECT_NEAR(rows[4 + 2 * i].a.dot(e) - rows[4 + 2 * i].b, u(i) - u_ub(i), tol);
      EXPECT_NEAR(rows[5 + 2 * i].a.dot(e) - rows[5 + 2 * i].b, u_lb(i) - u(i), tol);
    }
    for (std::size_t j = 0; j < halfplanes.size(); ++j) {
      const Eigen::Vector2d p(x(0), x(1));
      EXPECT_NEAR(rows[12 + j].a.dot(e) - rows[12 + j].b, halfplanes[j].offset - halfplanes[j].n.dot(p), tol);
    }
  }
}

/// The paper's stage-2 setting: P, K from the DARE of the hover model (Q = I, R = 0.02 I), the
/// rotor bounds -+ m g / 4 and two obstacle halfplanes near (4, 4).
struct HoverStage2 {
  DareResult dare;
  double u_max = test::kMass * test::kGravity / 4.0;
  InputVector u_lb = InputVector::Constant(-u_max), u_ub = InputVector::Constant(u_max);
  std::vector<PositionHalfplane> halfplanes = {{Eigen::Vector2d(0.6, 0.8), 5.5},
                                               {Eigen::Vector2d(-1.0, 0.0), -6.0}};
  HoverStage2() {
    StateMatrix A;
    InputMatrix B;
    test::hover_zoh(A, B);
    dare = solve_dare(A, B, StateMatrix::Identity(), 0.02 * InputWeightMatrix::Identity());
  }
};

TEST(TerminalConstraints, HoverLqrTerminalSetSampledCheck) {
  // Stage-2 set of the paper, target in free space near one obstacle halfplane.
  const HoverStage2 h;
  const DareResult& dare = h.dare;
  ASSERT_TRUE(dare.ok) << dare.error;
  StateVector s_r = StateVector::Zero();
  s_r.head<3>() << 4.0, 4.0, 1.0;
  const auto rows = terminal_constraints(s_r, InputVector::Zero(), dare.K, 0.5, h.u_lb, h.u_ub, h.halfplanes);
  const TerminalLevel level = largest_terminal_level(dare.P, rows);
  ASSERT_GT(level.c_max, 0.0);
  Random rng(17);
  check_level(dare.P, rows, level, rng, 20000);
  RecordProperty("c_max", std::to_string(level.c_max));
  RecordProperty("binding", level.binding);
}

TEST(TerminalLevelTable, GivesExactlyTheLevelOfTheRowsAtEveryTarget) {
  // The closed loop's per-step form: a'P^-1 a once, the slacks per target. Over targets inside
  // and outside the tilt, input and halfplane rows, it must give the very numbers (and binding
  // row) of largest_terminal_level on terminal_constraints' rows.
  const HoverStage2 h;
  const DareResult& dare = h.dare;
  ASSERT_TRUE(dare.ok) << dare.error;
  const double u_max = h.u_max, max_tilt = 0.5;
  const InputVector &u_lb = h.u_lb, &u_ub = h.u_ub;
  const std::vector<PositionHalfplane>& halfplanes = h.halfplanes;
  TerminalLevelTable table(dare.P, dare.K, max_tilt, u_lb, u_ub, halfplanes);
  Random rng(23);
  int violated = 0, bounded = 0;
  for (int i = 0; i < 500; ++i) {
    StateVector s_r = StateVector::Zero();
    s_r(state_index::kX) = rng.uniform(0.0, 8.0);
    s_r(state_index::kY) = rng.uniform(0.0, 8.0);
    s_r(state_index::kZ) = rng.uniform(0.5, 2.0);
    s_r(state_index::kPhi) = rng.uniform(-0.6, 0.6);
    s_r(state_index::kTheta) = rng.uniform(-0.6, 0.6);
    InputVector u_r;
    for (int j = 0; j < kInputs; ++j) u_r(j) = rng.uniform(-1.1 * u_max, 1.1 * u_max);
    const TerminalLevel want = largest_terminal_level(
        dare.P, terminal_constraints(s_r, u_r, dare.K, max_tilt, u_lb, u_ub, halfplanes));
    const TerminalLevelTable::Level got = table.level(s_r, u_r);
    ASSERT_EQ(got.c_max, want.c_max) << i;
    ASSERT_EQ(got.binding_index, want.binding_index) << i;
    if (got.binding_index >= 0) {
      EXPECT_EQ(table.name(got.binding_index), want.binding) << i;
    }
    violated += got.c_max == 0.0;
    bounded += got.c_max > 0.0 && std::isfinite(got.c_max);
  }
  EXPECT_GT(violated, 50);  // both kinds of target were drawn
  EXPECT_GT(bounded, 50);
  StateVector bad = StateVector::Zero();
  bad(state_index::kPhi) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(table.level(bad, InputVector::Zero()), std::invalid_argument);
  EXPECT_THROW(TerminalLevelTable(Eigen::MatrixXd::Identity(3, 3), dare.K, max_tilt, u_lb, u_ub, {}),
               std::invalid_argument);
}

TEST(TerminalConstraints, TargetBehindHalfplaneGivesZero) {
  StateVector s_r = StateVector::Zero();  // p_r = (0, 0)
  const GainMatrix K = GainMatrix::Zero();
  const auto rows = terminal_constraints(s_r, InputVector::Zero(), K, 0.5, InputVector::Constant(-1.0),
                                         InputVector::Constant(1.0), {{Eigen::Vector2d(1.0, 0.0), 0.5}});
  const TerminalLevel level = largest_terminal_level(Eigen::MatrixXd::Identity(kStates, kStates), rows);
  EXPECT_EQ(level.c_max, 0.0);
  EXPECT_EQ(level.binding, "halfplane 0");
}

}  // namespace
}  // namespace quadmpc::design
