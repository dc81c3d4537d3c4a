// Target selector: its steady-state equations, the closed form under constant wind
// (theta_r = -a_x/g, phi_r = a_y/g, u_i = -m a_z/4), bounds, and the best-effort fallback.
// The model is built here by hand (Euler, and an exact ZOH by the finite exponential series of
// the nilpotent hover Jacobian) so this test does not depend on the model component.
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "quadmpc/common/random.hpp"
#include "quadmpc/target/target_selector.hpp"

namespace quadmpc::target {
namespace {

constexpr double kMass = 0.468, kArm = 0.225, kIxx = 4.856e-3, kIyy = 4.856e-3, kIzz = 8.801e-3;
constexpr double kKappa = 0.0383;  // yaw moment coefficient [m]
constexpr double kG = 9.81, kDt = 0.1, kMaxTilt = 0.5;
namespace si = state_index;

// Continuous hover Jacobians at the yaw `yaw` [rad] (docs/model.md; the paper model has yaw 0):
// the tilts accelerate along the yawed body axes, and the full model adds psidot = r and
// rdot = kappa (F1 - F2 + F3 - F4) / Izz.
template <int NX>
void hover_jacobians(StateMatrixN<NX>& Ac, InputMatrixN<NX>& Bc, double yaw = 0.0) {
  Ac.setZero();
  Bc.setZero();
  Ac(si::kX, si::kVx) = Ac(si::kY, si::kVy) = Ac(si::kZ, si::kVz) = 1.0;
  Ac(si::kVx, si::kTheta) = kG * std::cos(yaw);
  Ac(si::kVx, si::kPhi) = kG * std::sin(yaw);
  Ac(si::kVy, si::kTheta) = kG * std::sin(yaw);
  Ac(si::kVy, si::kPhi) = -kG * std::cos(yaw);
  Ac(si::kPhi, si::kPhiDot) = Ac(si::kTheta, si::kThetaDot) = 1.0;
  Bc.row(si::kVz).setConstant(1.0 / kMass);
  Bc(si::kPhiDot, 1) = kArm / kIxx;
  Bc(si::kPhiDot, 3) = -kArm / kIxx;
  Bc(si::kThetaDot, 2) = kArm / kIyy;
  Bc(si::kThetaDot, 0) = -kArm / kIyy;
  if constexpr (NX == kFullStates) {
    Ac(si::kPsi, si::kR) = 1.0;
    Bc.row(si::kR) << kKappa / kIzz, -kKappa / kIzz, kKappa / kIzz, -kKappa / kIzz;
  }
}

template <int NX = kStates>
DisturbanceMatrixN<NX> continuous_bd() {
  DisturbanceMatrixN<NX> Bd = DisturbanceMatrixN<NX>::Zero();
  Bd.template middleRows<3>(si::kVx).setIdentity();
  return Bd;
}

/// The full model's Euler discretization at the yaw `yaw` [rad].
BasicSteadyStateModel<kFullStates> full_euler_model(double yaw) {
  StateMatrixN<kFullStates> Ac;
  InputMatrixN<kFullStates> Bc;
  hover_jacobians<kFullStates>(Ac, Bc, yaw);
  BasicSteadyStateModel<kFullStates> model;
  model.A = StateMatrixN<kFullStates>::Identity() + Ac * kDt;
  model.B = Bc * kDt;
  model.Bd = continuous_bd<kFullStates>() * kDt;
  return model;
}

SteadyStateModel euler_model() {
  StateMatrix Ac;
  InputMatrix Bc;
  hover_jacobians<kStates>(Ac, Bc);
  SteadyStateModel model;
  model.A = StateMatrix::Identity() + Ac * kDt;
  model.B = Bc * kDt;
  model.Bd = continuous_bd() * kDt;
  return model;
}

SteadyStateModel zoh_model() {
  // exp([[Ac, Bc, Bdc], [0, 0, 0]] dt): the block matrix is nilpotent (chains of length <= 5),
  // so the series terminates and is exact.
  constexpr int n = kStates + kInputs + kDisturbances;
  Eigen::Matrix<double, n, n> M = Eigen::Matrix<double, n, n>::Zero();
  StateMatrix Ac;
  InputMatrix Bc;
  hover_jacobians<kStates>(Ac, Bc);
  M.topLeftCorner<kStates, kStates>() = Ac * kDt;
  M.block<kStates, kInputs>(0, kStates) = Bc * kDt;
  M.block<kStates, kDisturbances>(0, kStates + kInputs) = continuous_bd() * kDt;
  Eigen::Matrix<double, n, n> E = Eigen::Matrix<double, n, n>::Identity(), term = E;
  for (int k = 1; k <= 8; ++k) {
    term = (term * M / static_cast<double>(k)).eval();
    E += term;
  }
  EXPECT_EQ(term.cwiseAbs().maxCoeff(), 0.0);  // nilpotent: the series has ended
  SteadyStateModel model;
  model.A = E.topLeftCorner<kStates, kStates>();
  model.B = E.block<kStates, kInputs>(0, kStates);
  model.Bd = E.block<kStates, kDisturbances>(0, kStates + kInputs);
  return model;
}

TargetBounds paper_bounds() {
  TargetBounds b;
  b.x_lb(si::kPhi) = b.x_lb(si::kTheta) = -kMaxTilt;
  b.x_ub(si::kPhi) = b.x_ub(si::kTheta) = kMaxTilt;
  b.u_lb.setConstant(-kMass * kG / 4.0);
  b.u_ub.setConstant(kMass * kG / 4.0);
  return b;
}

Eigen::MatrixXd yaw_row() {
  Eigen::MatrixXd E(1, kInputs);
  E << 1, -1, 1, -1;
  return E;
}

template <int NX>
void expect_steady_state(const BasicSteadyStateModel<NX>& model, const BasicTargetResult<NX>& res,
                         const Vector3& r, const DisturbanceVector& d, double tol) {
  const StateVectorN<NX> residual =
      (StateMatrixN<NX>::Identity() - model.A) * res.x_r - model.B * res.u_r - model.Bd * d;
  EXPECT_LE(residual.cwiseAbs().maxCoeff(), tol);
  EXPECT_LE(res.steady_state_residual, tol);
  EXPECT_LE((res.x_r.template head<3>() - r).cwiseAbs().maxCoeff(), tol);
}

void expect_within_bounds(const TargetBounds& b, const TargetResult& res, double tol) {
  for (int i = 0; i < kStates; ++i) {
    EXPECT_GE(res.x_r(i), b.x_lb(i) - tol);
    EXPECT_LE(res.x_r(i), b.x_ub(i) + tol);
  }
  for (int i = 0; i < kInputs; ++i) {
    EXPECT_GE(res.u_r(i), b.u_lb(i) - tol);
    EXPECT_LE(res.u_r(i), b.u_ub(i) + tol);
  }
}

class TargetSelectorTest : public ::testing::TestWithParam<bool> {  // true: ZOH
 protected:
  SteadyStateModel model() const { return GetParam() ? zoh_model() : euler_model(); }
};

TEST_P(TargetSelectorTest, NoWindIsHoverAtReference) {
  const SteadyStateModel m = model();
  TargetSelector selector;
  selector.configure(m, paper_bounds(), yaw_row());
  const Vector3 r(3.0, -2.0, 1.5);
  const TargetResult res = selector.select(r, DisturbanceVector::Zero());
  ASSERT_EQ(res.status, TargetStatus::kExact);
  EXPECT_TRUE(res.exact);
  expect_steady_state(m, res, r, DisturbanceVector::Zero(), 1e-10);
  EXPECT_LE(res.x_r.tail<7>().cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE(res.u_r.cwiseAbs().maxCoeff(), 1e-12);
}

TEST_P(TargetSelectorTest, ConstantWindMatchesClosedForm) {
  const SteadyStateModel m = model();
  const TargetBounds bounds = paper_bounds();
  TargetSelector selector;
  selector.configure(m, bounds, yaw_row());
  Random rng(21);
  for (int trial = 0; trial < 100; ++trial) {
    // Winds the bounds can hold: |a_x|, |a_y| < g tan-free limit g * 0.5, |a_z| < g.
    const DisturbanceVector d(rng.uniform(-4.5, 4.5), rng.uniform(-4.5, 4.5),
                              rng.uniform(-9.0, 9.0));
    const Vector3 r(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(0, 5));
    const TargetResult res = selector.select(r, d);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_EQ(res.status, TargetStatus::kExact);
    expect_steady_state(m, res, r, d, 1e-10);
    expect_within_bounds(bounds, res, 1e-12);
    EXPECT_NEAR(res.x_r(si::kTheta), -d.x() / kG, 1e-10);
    EXPECT_NEAR(res.x_r(si::kPhi), d.y() / kG, 1e-10);
    for (int k : {si::kVx, si::kVy, si::kVz, si::kPhiDot, si::kThetaDot}) {
      EXPECT_NEAR(res.x_r(k), 0.0, 1e-10);
    }
    // Minimal input: equal split of the force that cancels the vertical wind.
    for (int i = 0; i < kInputs; ++i) EXPECT_NEAR(res.u_r(i), -kMass * d.z() / 4.0, 1e-10);
    EXPECT_NEAR(res.u_r(0) - res.u_r(1) + res.u_r(2) - res.u_r(3), 0.0, 1e-12);  // yaw torque
    EXPECT_LE(res.tracking_error, 1e-10);
  }
}

TEST_P(TargetSelectorTest, StrongWindFallsBackWithTiltAtBound) {
  const SteadyStateModel m = model();
  const TargetBounds bounds = paper_bounds();
  TargetSelector selector;
  selector.configure(m, bounds, yaw_row());
  const Vector3 r(1.0, 2.0, 3.0);
  const DisturbanceVector d(6.0, 1.0, 0.5);  // -a_x/g = -0.61 beyond the 0.5 rad bound
  const TargetResult res = selector.select(r, d);
  EXPECT_EQ(res.status, TargetStatus::kBestEffort);
  EXPECT_FALSE(res.exact);
  EXPECT_NEAR(res.x_r(si::kTheta), -kMaxTilt, 1e-7);
  expect_within_bounds(bounds, res, 1e-9);
  // What can still hold does: position, roll against a_y, vertical force, zero rates.
  EXPECT_NEAR(res.x_r(si::kPhi), d.y() / kG, 1e-6);
  EXPECT_LE(res.tracking_error, 1e-6);
  for (int i = 0; i < kInputs; ++i) EXPECT_NEAR(res.u_r(i), -kMass * d.z() / 4.0, 1e-6);
  EXPECT_NEAR(res.u_r(0) - res.u_r(1) + res.u_r(2) - res.u_r(3), 0.0, 1e-10);
  // The target holds exactly against the wind it can: all but a_x - g * max_tilt of it.
  EXPECT_NEAR(res.unmet_disturbance.x(), 6.0 - kG * kMaxTilt, 1e-6);
  EXPECT_NEAR(res.unmet_disturbance.y(), 0.0, 1e-6);
  EXPECT_NEAR(res.unmet_disturbance.z(), 0.0, 1e-6);
  const StateVector held = (StateMatrix::Identity() - m.A) * res.x_r - m.B * res.u_r -
                           m.Bd * (d - res.unmet_disturbance);
  EXPECT_LE(held.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(res.steady_state_residual,
              (m.Bd * res.unmet_disturbance).cwiseAbs().maxCoeff(), 1e-10);
  for (int k : {si::kVx, si::kVy, si::kVz, si::kPhiDot, si::kThetaDot}) {
    EXPECT_NEAR(res.x_r(k), 0.0, 1e-8);
  }
}

TEST_P(TargetSelectorTest, ReferenceOutsidePositionBoundsIsClipped) {
  const SteadyStateModel m = model();
  TargetBounds bounds = paper_bounds();
  bounds.x_lb.head<3>().setConstant(-5.0);
  bounds.x_ub.head<3>().setConstant(5.0);
  TargetSelector selector;
  selector.configure(m, bounds, yaw_row());
  const DisturbanceVector d(1.0, 0.0, 0.0);
  const TargetResult res = selector.select(Vector3(8.0, 0.0, 1.0), d);
  EXPECT_EQ(res.status, TargetStatus::kBestEffort);
  EXPECT_NEAR(res.x_r(si::kX), 5.0, 1e-7);
  EXPECT_NEAR(res.tracking_error, 3.0, 1e-6);
  EXPECT_NEAR(res.x_r(si::kTheta), -1.0 / kG, 1e-7);
  EXPECT_LE(res.steady_state_residual, 1e-7);
}

TEST_P(TargetSelectorTest, WithoutYawRowInputIsStillMinimal) {
  const SteadyStateModel m = model();
  TargetSelector selector;
  selector.configure(m, paper_bounds(), Eigen::MatrixXd(0, kInputs));
  const DisturbanceVector d(0.5, -0.3, -2.0);
  const TargetResult res = selector.select(Vector3(0, 0, 1), d);
  ASSERT_TRUE(res.exact);
  for (int i = 0; i < kInputs; ++i) EXPECT_NEAR(res.u_r(i), -kMass * d.z() / 4.0, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(EulerAndZoh, TargetSelectorTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Zoh" : "Euler"; });

TEST(TargetSelector, FullModelHoldsTheGoalYawWithoutAYawTorqueEquality) {
  // docs/model.md: the full model's target tracks [position; goal.yaw] and has no yaw-torque
  // row; nothing in a steady state needs a yaw torque, so the minimal input has none.
  using FullSelector = BasicTargetSelector<kFullStates>;
  for (const double yaw : {0.0, 0.7, -2.5}) {  // [rad]
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    const auto m = full_euler_model(yaw);
    BasicTargetBounds<kFullStates> bounds;
    bounds.x_lb(si::kPhi) = bounds.x_lb(si::kTheta) = -kMaxTilt;
    bounds.x_ub(si::kPhi) = bounds.x_ub(si::kTheta) = kMaxTilt;
    bounds.u_lb.setConstant(-kMass * kG / 4.0);
    bounds.u_ub.setConstant(kMass * kG / 4.0);
    FullSelector selector;
    selector.configure(m, bounds, Eigen::MatrixXd(0, kInputs));
    const Vector3 r(3.0, -2.0, 1.5);
    // Hover: the target is the goal, level, at rest, with zero input deviation.
    const auto hover = selector.select(r, DisturbanceVector::Zero(), yaw);
    ASSERT_EQ(hover.status, TargetStatus::kExact);
    expect_steady_state(m, hover, r, DisturbanceVector::Zero(), 1e-10);
    EXPECT_NEAR(hover.x_r(si::kPsi), yaw, 1e-10);
    EXPECT_LE(hover.x_r.segment<6>(si::kVx).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE(std::abs(hover.x_r(si::kR)), 1e-10);
    EXPECT_LE(hover.u_r.cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE(hover.yaw_error, 1e-10);
    // Under wind: a steady state at the goal and the yaw, the tilt that cancels the wind in
    // the yawed frame, the vertical force split equally, still no yaw torque.
    const DisturbanceVector d(1.5, -2.0, -3.0);
    const auto wind = selector.select(r, d, yaw);
    ASSERT_EQ(wind.status, TargetStatus::kExact);
    expect_steady_state(m, wind, r, d, 1e-10);
    EXPECT_NEAR(wind.x_r(si::kPsi), yaw, 1e-10);
    const double c = std::cos(yaw), s = std::sin(yaw);
    EXPECT_NEAR(kG * (c * wind.x_r(si::kTheta) + s * wind.x_r(si::kPhi)), -d.x(), 1e-9);
    EXPECT_NEAR(kG * (s * wind.x_r(si::kTheta) - c * wind.x_r(si::kPhi)), -d.y(), 1e-9);
    for (int i = 0; i < kInputs; ++i) EXPECT_NEAR(wind.u_r(i), -kMass * d.z() / 4.0, 1e-9);
    EXPECT_NEAR(wind.u_r(0) - wind.u_r(1) + wind.u_r(2) - wind.u_r(3), 0.0, 1e-10);  // yaw torque
  }
}

TEST(TargetSelector, UnboundedVerticalWindSaturatesRotors) {
  const SteadyStateModel m = euler_model();
  const TargetBounds bounds = paper_bounds();
  TargetSelector selector;
  selector.configure(m, bounds, yaw_row());
  // a_z = -20 needs sum(u) = 9.36 N > 4 * m g / 4 = 4.59 N.
  const TargetResult res = selector.select(Vector3(0, 0, 1), DisturbanceVector(0, 0, -20.0));
  EXPECT_EQ(res.status, TargetStatus::kBestEffort);
  for (int i = 0; i < kInputs; ++i) EXPECT_NEAR(res.u_r(i), kMass * kG / 4.0, 1e-7);
}

TEST(TargetSelector, RejectsBadConfiguration) {
  TargetSelector selector;
  EXPECT_FALSE(selector.configured());
  TargetBounds bad = paper_bounds();
  bad.x_lb(0) = 1.0;
  bad.x_ub(0) = 0.0;
  EXPECT_THROW(selector.configure(euler_model(), bad, yaw_row()), std::invalid_argument);
  EXPECT_THROW(selector.configure(euler_model(), paper_bounds(), Eigen::MatrixXd::Ones(1, 3)),
               std::invalid_argument);
  EXPECT_THROW(selector.configure(euler_model(), paper_bounds(), Eigen::MatrixXd::Ones(5, 4)),
               std::invalid_argument);
  EXPECT_FALSE(selector.configured());
  selector.configure(euler_model(), paper_bounds(), yaw_row());
  EXPECT_TRUE(selector.configured());
}

}  // namespace
}  // namespace quadmpc::target
