// Attitude compensation (controller.attitude_compensation): the Euler kinematics against the
// plant's, the required torque against the rigid body's response, the thrust it keeps, and over
// a control period the Euler angles where the linear model puts them, to fourth order in dt.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadmpc/model/attitude_compensation.hpp"
#include "quadmpc/plant/quadrotor.hpp"

using namespace quadmpc;
using namespace quadmpc::model;

namespace {

/// The shipped vehicle with unequal roll and pitch inertia, so the gyroscopic torque is not zero.
plant::QuadrotorParams params() {
  plant::QuadrotorParams p = plant::QuadrotorParams::from(VehicleParams{}, 9.81);
  p.inertia = Vector3(4.0e-3, 6.5e-3, 8.8e-3);
  return p;
}

/// The plant at attitude eta and body rates omega (position and velocity zero).
PlantState plant_state(const Vector3& eta, const Vector3& omega) {
  PlantState x = PlantState::Zero();
  x.segment<3>(plant_index::kPhi) = eta;
  x.segment<3>(plant_index::kP) = omega;
  return x;
}

Vector3 random_vector(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> U(-spread, spread);
  return {U(rng), U(rng), U(rng)};
}

/// The body torque [N m] of the rotor force deviations u [N] (as plant::dynamics writes it).
Vector3 torque(const plant::QuadrotorParams& p, const InputVector& u) {
  const double L = p.arm_length, k = p.yaw_moment_coefficient;
  return {L * (u(1) - u(3)), L * (u(2) - u(0)), k * (u(0) - u(1) + u(2) - u(3))};
}

/// The model's Euler angle accelerations J^-1 tau for the input deviations u [N].
Vector3 model_acceleration(const plant::QuadrotorParams& p, const InputVector& u) {
  return torque(p, u).cwiseQuotient(p.inertia);
}

/// |eta(dt) - (eta + eta_dot dt + a dt^2 / 2)| [rad] after one period of the plant holding the
/// rotor forces hover + u from (eta, omega = W eta_dot).
double end_angle_error(const plant::QuadrotorParams& p, const Vector3& eta, const Vector3& eta_dot,
                       const InputVector& u_model, const InputVector& u_applied, double dt) {
  const PlantState x0 = plant_state(eta, body_rates(eta, eta_dot));
  const InputVector F = u_applied + InputVector::Constant(p.hover_force());
  const PlantState x1 = plant::simulate_period(p, x0, F, Vector3::Zero(), dt, 200);
  const Vector3 a = model_acceleration(p, u_model);
  return (x1.segment<3>(plant_index::kPhi) - (eta + eta_dot * dt + 0.5 * a * dt * dt)).norm();
}

}  // namespace

TEST(AttitudeCompensation, EulerRatesAreThePlantsKinematicsAndBodyRatesTheirInverse) {
  const auto p = params();
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 eta = random_vector(rng, 1.2), omega = random_vector(rng, 3.0);
    const PlantState dx = plant::dynamics<double>(p, plant_state(eta, omega), InputVector::Constant(1.0), Vector3::Zero());
    EXPECT_LT((euler_rates(eta, omega) - dx.segment<3>(plant_index::kPhi)).norm(), 1e-12) << trial;
    EXPECT_LT((body_rates(eta, euler_rates(eta, omega)) - omega).norm(), 1e-12 * (1.0 + omega.norm())) << trial;
  }
}

TEST(AttitudeCompensation, TheInstantsForcesGiveTheRigidBodyTheModelsEulerAccelerations) {
  // dt = 0: the plant's Euler angle accelerations d/dt W^-1 omega, by central differences along
  // the flow, equal the model's J^-1 tau_v; the total thrust is the model's.
  const auto p = params();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-0.6, 0.6);
  for (int trial = 0; trial < 30; ++trial) {
    const Vector3 eta = random_vector(rng, 1.0), eta_dot = random_vector(rng, 2.5);
    const InputVector u(U(rng), U(rng), U(rng), U(rng));
    const InputVector uc = compensate_attitude(p, u, eta, eta_dot, 0.0);
    EXPECT_NEAR(uc.sum(), u.sum(), 1e-12) << trial;
    const Vector3 omega = body_rates(eta, eta_dot);
    const PlantState dx = plant::dynamics<double>(p, plant_state(eta, omega), uc + InputVector::Constant(p.hover_force()),
                                                  Vector3::Zero());
    const Vector3 omega_dot = dx.segment<3>(plant_index::kP);
    const double h = 1e-5;
    const Vector3 eta_ddot =
        (euler_rates(eta + h * eta_dot, omega + h * omega_dot) - euler_rates(eta - h * eta_dot, omega - h * omega_dot)) /
        (2.0 * h);
    EXPECT_LT((eta_ddot - model_acceleration(p, u)).norm(), 1e-6 * (1.0 + eta_ddot.norm())) << trial;
    // required_torque is the torque of those forces.
    EXPECT_LT((torque(p, uc) - required_torque(p.inertia, eta, eta_dot, model_acceleration(p, u))).norm(), 1e-12) << trial;
  }
}

TEST(AttitudeCompensation, AtHoverTheForcesAreTheModels) {
  const auto p = params();
  const InputVector u(0.3, -0.1, 0.2, -0.25);
  EXPECT_LT((compensate_attitude(p, u, Vector3::Zero(), Vector3::Zero(), 0.0) - u).norm(), 1e-12);
  // Thrust alone, over a period: no torque is needed along the path that stays at hover.
  const InputVector thrust = InputVector::Constant(0.4);
  EXPECT_LT((compensate_attitude(p, thrust, Vector3::Zero(), Vector3::Zero(), 0.1) - thrust).norm(), 1e-12);
}

TEST(AttitudeCompensation, OverAPeriodTheEulerAnglesEndWhereTheModelPutsThemToFourthOrder) {
  // From a rolled, pitched and turning vehicle, held forces: the end-of-period angle error of
  // the compensated forces falls like dt^4 (halving dt divides it by about 16; measured 28, 21,
  // 18), the uncompensated one like dt^2 only, and at the loop's period (0.1 s) the first is
  // below 1 % of the second (measured 1.2e-4 against 2.4e-2 rad).
  const auto p = params();
  const Vector3 eta(0.3, -0.4, 0.2), eta_dot(1.5, -2.0, 0.5);
  const InputVector u(0.5, -0.3, 0.2, -0.1);
  double previous_with = 0.0, previous_without = 0.0;
  for (const double dt : {0.1, 0.05, 0.025, 0.0125}) {
    const double with = end_angle_error(p, eta, eta_dot, u, compensate_attitude(p, u, eta, eta_dot, dt), dt);
    const double without = end_angle_error(p, eta, eta_dot, u, u, dt);
    EXPECT_LT(with, 0.01 * without) << dt;
    if (previous_with > 0.0) {
      EXPECT_GT(previous_with / with, 14.0) << dt;
      EXPECT_LT(previous_with / with, 32.0) << dt;
      EXPECT_GT(previous_without / without, 3.5) << dt;
      EXPECT_LT(previous_without / without, 4.5) << dt;
    }
    previous_with = with;
    previous_without = without;
  }
}
