#include <gtest/gtest.h>

#include <cmath>

#include "quadmpc/plant/quadrotor.hpp"

using namespace quadmpc;
using namespace quadmpc::plant;

namespace {
QuadrotorParams params() { return QuadrotorParams::from(VehicleParams{}, 9.81); }
}  // namespace

TEST(Quadrotor, HoverIsAnEquilibrium) {
  const auto prm = params();
  const PlantState x = hover_state(Vector3(1.0, -2.0, 3.0));
  const InputVector F = InputVector::Constant(prm.hover_force());
  const PlantState dx = dynamics<double>(prm, x, F, Vector3::Zero());
  EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-14);
  const PlantState x1 = simulate_period(prm, x, F, Vector3::Zero(), 1.0, 10);
  EXPECT_LT((x1 - x).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Quadrotor, FreeFallIsExactUnderRk4) {
  // With no thrust the motion is a polynomial of degree 2 in t, which RK4 integrates exactly.
  const auto prm = params();
  PlantState x = hover_state(Vector3(0.0, 0.0, 10.0));
  x(plant_index::kVx) = 0.5;
  const double t = 1.3;
  const PlantState x1 = simulate_period(prm, x, InputVector::Zero(), Vector3::Zero(), t, 3);
  EXPECT_NEAR(x1(plant_index::kZ), 10.0 - 0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(x1(plant_index::kVz), -9.81 * t, 1e-12);
  EXPECT_NEAR(x1(plant_index::kX), 0.5 * t, 1e-12);
}

TEST(Quadrotor, WindIsAnAcceleration) {
  const auto prm = params();
  const InputVector F = InputVector::Constant(prm.hover_force());
  const Vector3 a(0.3, -0.2, 0.1);
  const double t = 2.0;
  const PlantState x1 = simulate_period(prm, hover_state(Vector3::Zero()), F, a, t, 20);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x1(i), 0.5 * a(i) * t * t, 1e-12);
    EXPECT_NEAR(x1(3 + i), a(i) * t, 1e-12);
  }
}

TEST(Quadrotor, TorqueSignsMatchThePaper) {
  // F2 > F4 rolls positive, F3 > F1 pitches positive; at psi = 0 pitch accelerates +x, roll -y.
  const auto prm = params();
  const double h = prm.hover_force();
  PlantState x = hover_state(Vector3::Zero());
  const PlantState d_roll = dynamics<double>(prm, x, InputVector(h, h + 0.01, h, h - 0.01), Vector3::Zero());
  EXPECT_GT(d_roll(plant_index::kP), 0.0);
  const PlantState d_pitch = dynamics<double>(prm, x, InputVector(h - 0.01, h, h + 0.01, h), Vector3::Zero());
  EXPECT_GT(d_pitch(plant_index::kQ), 0.0);
  x(plant_index::kTheta) = 0.1;
  EXPECT_GT((dynamics<double>(prm, x, InputVector::Constant(h), Vector3::Zero()))(plant_index::kVx), 0.0);
  x(plant_index::kTheta) = 0.0;
  x(plant_index::kPhi) = 0.1;
  EXPECT_LT((dynamics<double>(prm, x, InputVector::Constant(h), Vector3::Zero()))(plant_index::kVy), 0.0);
  // F1 - F2 + F3 - F4 != 0 spins the yaw.
  const PlantState d_yaw = dynamics<double>(prm, hover_state(Vector3::Zero()), InputVector(h + 0.01, h, h + 0.01, h), Vector3::Zero());
  EXPECT_NEAR(d_yaw(plant_index::kR), prm.yaw_moment_coefficient * 0.02 / prm.inertia(2), 1e-12);
}

TEST(Quadrotor, Rk4ConvergesAtFourthOrder) {
  // A tumbling manoeuvre: compare to a very fine reference and check error ratios near 2^4.
  const auto prm = params();
  PlantState x0 = hover_state(Vector3::Zero());
  x0(plant_index::kPhi) = 0.3; x0(plant_index::kTheta) = -0.2; x0(plant_index::kPsi) = 0.4;
  x0(plant_index::kP) = 1.0; x0(plant_index::kQ) = -2.0; x0(plant_index::kR) = 3.0;
  const double h = prm.hover_force();
  const InputVector F(h * 1.2, h * 0.7, h * 1.1, h * 0.9);
  const double T = 1.0;
  const PlantState ref = simulate_period(prm, x0, F, Vector3(0.1, 0.0, 0.0), T, 4096);
  double prev = 0.0;
  for (int n : {16, 32, 64, 128}) {
    const double err = (simulate_period(prm, x0, F, Vector3(0.1, 0.0, 0.0), T, n) - ref).norm();
    if (prev > 0.0) {
      const double order = std::log2(prev / err);
      EXPECT_GT(order, 3.8) << "n = " << n;
      EXPECT_LT(order, 4.2) << "n = " << n;
    }
    prev = err;
  }
}
