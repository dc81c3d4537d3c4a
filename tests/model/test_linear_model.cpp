#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "quadmpc/model/linear_model.hpp"

using namespace quadmpc;
using namespace quadmpc::model;

namespace {
plant::QuadrotorParams params() { return plant::QuadrotorParams::from(VehicleParams{}, 9.81); }

// Central finite differences of the plant, step h.
PlantJacobians finite_difference(const plant::QuadrotorParams& prm, const PlantState& x,
                                 const InputVector& F, const Vector3& w, double h) {
  PlantJacobians J;
  for (int j = 0; j < kPlantStates; ++j) {
    PlantState xp = x, xm = x;
    xp(j) += h; xm(j) -= h;
    J.A.col(j) = (plant::dynamics<double>(prm, xp, F, w) - plant::dynamics<double>(prm, xm, F, w)) / (2 * h);
  }
  for (int j = 0; j < kInputs; ++j) {
    InputVector Fp = F, Fm = F;
    Fp(j) += h; Fm(j) -= h;
    J.B.col(j) = (plant::dynamics<double>(prm, x, Fp, w) - plant::dynamics<double>(prm, x, Fm, w)) / (2 * h);
  }
  return J;
}

// Central finite differences of the plant w.r.t. the wind acceleration a_wind [m/s^2], step h.
Eigen::Matrix<double, kPlantStates, 3> wind_finite_difference(const plant::QuadrotorParams& prm, const PlantState& x,
                                                              const InputVector& F, const Vector3& w, double h) {
  Eigen::Matrix<double, kPlantStates, 3> D;
  for (int j = 0; j < 3; ++j) {
    Vector3 wp = w, wm = w;
    wp(j) += h; wm(j) -= h;
    D.col(j) = (plant::dynamics<double>(prm, x, F, wp) - plant::dynamics<double>(prm, x, F, wm)) / (2 * h);
  }
  return D;
}
}  // namespace

TEST(LinearModel, JacobiansMatchFiniteDifferencesAtHoverAndAway) {
  const auto prm = params();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-0.6, 0.6);
  for (int trial = 0; trial < 6; ++trial) {
    PlantState x = PlantState::Zero();
    InputVector F = InputVector::Constant(prm.hover_force());
    if (trial > 0) {
      for (int i = 0; i < kPlantStates; ++i) x(i) = U(rng);
      for (int i = 0; i < kInputs; ++i) F(i) *= 1.0 + U(rng);
    }
    const Vector3 w(0.2, -0.1, 0.05);
    const PlantJacobians J = plant_jacobians(prm, x, F, w);
    const PlantJacobians Jfd = finite_difference(prm, x, F, w, 1e-6);
    EXPECT_LT((J.A - Jfd.A).cwiseAbs().maxCoeff(), 1e-6 * (1 + J.A.cwiseAbs().maxCoeff())) << trial;
    EXPECT_LT((J.B - Jfd.B).cwiseAbs().maxCoeff(), 1e-6 * (1 + J.B.cwiseAbs().maxCoeff())) << trial;
  }
}

TEST(LinearModel, HoverModelHasTheCorrectedPaperStructure) {
  // docs/model.md: derived by AD, checked entry by entry.
  const auto prm = params();
  const ContinuousModel c = linearize_at_hover(prm);
  using namespace state_index;
  StateMatrix Ac = StateMatrix::Zero();
  Ac(kX, kVx) = Ac(kY, kVy) = Ac(kZ, kVz) = 1.0;
  Ac(kVx, kTheta) = prm.gravity;
  Ac(kVy, kPhi) = -prm.gravity;
  Ac(kPhi, kPhiDot) = Ac(kTheta, kThetaDot) = 1.0;
  InputMatrix Bc = InputMatrix::Zero();
  Bc.row(kVz).setConstant(1.0 / prm.mass);
  Bc(kPhiDot, 1) = prm.arm_length / prm.inertia(0);
  Bc(kPhiDot, 3) = -prm.arm_length / prm.inertia(0);
  Bc(kThetaDot, 2) = prm.arm_length / prm.inertia(1);
  Bc(kThetaDot, 0) = -prm.arm_length / prm.inertia(1);
  EXPECT_LT((c.Ac - Ac).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.Bc - Bc).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LinearModel, DroppedYawStatesDoNotAffectTheKeptRowsAtHover) {
  const auto prm = params();
  const PlantJacobians J = plant_jacobians(prm, PlantState::Zero(), InputVector::Constant(prm.hover_force()), Vector3::Zero());
  for (int i = 0; i < kStates; ++i) {
    EXPECT_EQ(J.A(kPlantIndexOf[i], plant_index::kPsi), 0.0);
    EXPECT_EQ(J.A(kPlantIndexOf[i], plant_index::kR), 0.0);
  }
}

TEST(LinearModel, FullModelIsTheFiniteDifferenceJacobianAtHoverWithTheGoalYaw) {
  // docs/model.md: the 12-state model is [x y z vx vy vz phi theta p q psi r] (phidot, thetadot
  // are the body rates p, q), u = F - m g/4 [N], the wind acceleration [m/s^2] the disturbance.
  using namespace plant_index;
  const int plant_of[kFullStates] = {kX, kY, kZ, kVx, kVy, kVz, kPhi, kTheta, kP, kQ, kPsi, kR};
  const auto prm = params();
  const InputVector F = InputVector::Constant(prm.hover_force());
  const Vector3 w = Vector3::Zero();
  for (const double yaw : {0.0, 0.7, -2.5}) {  // [rad]
    PlantState x = PlantState::Zero();
    x(kPsi) = yaw;
    const PlantJacobians Jfd = finite_difference(prm, x, F, w, 1e-6);
    const Eigen::Matrix<double, kPlantStates, 3> Wfd = wind_finite_difference(prm, x, F, w, 1e-6);
    const PlantJacobians J = plant_jacobians(prm, x, F, w);
    const double tol = 1e-6 * (1 + Jfd.A.cwiseAbs().maxCoeff() + Jfd.B.cwiseAbs().maxCoeff());
    EXPECT_LT((J.A - Jfd.A).cwiseAbs().maxCoeff(), tol) << "yaw " << yaw;
    EXPECT_LT((J.B - Jfd.B).cwiseAbs().maxCoeff(), tol) << "yaw " << yaw;
    // Nothing depends on psi itself at hover: the model holds for the absolute yaw.
    EXPECT_LT(Jfd.A.col(kPsi).cwiseAbs().maxCoeff(), tol) << "yaw " << yaw;
    const BasicContinuousModel<kFullStates> c = linearize_full_at_hover(prm, yaw);
    for (int i = 0; i < kFullStates; ++i) {
      for (int j = 0; j < kFullStates; ++j)
        EXPECT_NEAR(c.Ac(i, j), Jfd.A(plant_of[i], plant_of[j]), tol) << "Ac(" << i << ", " << j << ") yaw " << yaw;
      for (int j = 0; j < kInputs; ++j)
        EXPECT_NEAR(c.Bc(i, j), Jfd.B(plant_of[i], j), tol) << "Bc(" << i << ", " << j << ") yaw " << yaw;
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(c.Bdc(i, j), Wfd(plant_of[i], j), tol) << "Bdc(" << i << ", " << j << ") yaw " << yaw;
    }
  }
  // The yaw rows (docs/model.md): psidot = r, rdot = kappa (F1 - F2 + F3 - F4) / Izz.
  const BasicContinuousModel<kFullStates> c = linearize_full_at_hover(prm, 0.7);
  EXPECT_NEAR(c.Ac(state_index::kPsi, state_index::kR), 1.0, 1e-12);
  const double k = prm.yaw_moment_coefficient / prm.inertia(2);
  EXPECT_LT((c.Bc.row(state_index::kR) - Eigen::RowVector4d(k, -k, k, -k)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LinearModel, EulerApproachesZohAsDtShrinks) {
  const ContinuousModel c = linearize_at_hover(params());
  double prev = 0.0;
  for (double dt : {0.1, 0.05, 0.025, 0.0125}) {
    const DiscreteModel e = discretize(c, dt, Discretization::kEuler);
    const DiscreteModel z = discretize(c, dt, Discretization::kZoh);
    // One-step error per unit time: (exp(Ac dt) - I - Ac dt)/dt = Ac^2 dt/2 + O(dt^2), likewise B.
    const double err = ((e.A - z.A).norm() + (e.B - z.B).norm()) / dt;
    const double bound = dt * ((c.Ac * c.Ac).norm() + (c.Ac * c.Bc).norm());
    EXPECT_LT(err, bound) << dt;
    if (prev > 0.0) {
      EXPECT_NEAR(prev / err, 2.0, 0.1) << dt;  // first order in dt: halves with dt
    }
    prev = err;
  }
}

TEST(LinearModel, ZohIsExactForTheLinearizedDynamics) {
  const ContinuousModel c = linearize_at_hover(params());
  const double dt = 0.1;
  const DiscreteModel z = discretize(c, dt, Discretization::kZoh);
  EXPECT_LT((z.A - StateMatrix(c.Ac * dt).exp()).norm(), 1e-12);
  // Integrate the continuous linear ODE with a fine RK4 under a held input and compare.
  StateVector s = StateVector::Zero();
  s(state_index::kPhi) = 0.01;
  const StateVector s0 = s;
  const InputVector u(0.01, -0.02, 0.03, 0.0);
  const DisturbanceVector d(0.1, 0.2, -0.1);
  const int n = 1000;
  const double h = dt / n;
  auto f = [&](const StateVector& v) { return StateVector(c.Ac * v + c.Bc * u + c.Bdc * d); };
  for (int i = 0; i < n; ++i) {
    const StateVector k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2), k4 = f(s + h * k3);
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((z.A * s0 + z.B * u + z.Bd * d - s).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LinearModel, DiscreteModelPredictsThePlantForSmallDeviations) {
  const auto prm = params();
  const ContinuousModel c = linearize_at_hover(prm);
  const DiscreteModel z = discretize(c, 0.1, Discretization::kZoh);
  // The linearization error of one period shrinks quadratically with the deviation.
  double prev = 0.0;
  for (double eps : {1e-2, 5e-3, 2.5e-3}) {
    PlantState x = plant::hover_state(Vector3(1, 2, 3));
    x(plant_index::kPhi) = eps; x(plant_index::kVy) = eps; x(plant_index::kQ) = -eps;
    const InputVector u(eps, -eps, 0.5 * eps, 0.0);
    const PlantState x1 = plant::simulate_period(prm, x, InputVector::Constant(prm.hover_force()) + u, Vector3::Zero(), 0.1, 50);
    const double err = (plant_to_model(x1) - (z.A * plant_to_model(x) + z.B * u)).norm();
    if (prev > 0.0) {
      EXPECT_NEAR(prev / err, 4.0, 0.5) << eps;
    }
    prev = err;
  }
}
