// The plant's rotors (plant.rotor_time_constant, plant.rotor_force_std): the lagged force against
// its closed form, the climb it produces against the integral of that force, the noise's
// statistics and bounds, and the ideal rotors giving the ideal plant exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "quadmpc/plant/quadrotor.hpp"
#include "quadmpc/plant/rotors.hpp"

using namespace quadmpc;
using namespace quadmpc::plant;

namespace {

QuadrotorParams params() { return QuadrotorParams::from(VehicleParams{}, 9.81); }

TEST(Rotors, LagFollowsTheFirstOrderResponseAcrossPeriods) {
  const double tau = 0.05, dt = 0.1, F0 = 1.0;
  Rotors rotors(tau, 0.0, 10.0, InputVector::Constant(F0), Random(1));
  const InputVector command(2.0, 0.5, 1.0, 3.0);
  rotors.begin_period(command);
  for (double s : {0.0, 0.01, 0.05, 0.1}) {
    const InputVector expected = command + (InputVector::Constant(F0) - command) * std::exp(-s / tau);
    EXPECT_LT((rotors.force(s) - expected).cwiseAbs().maxCoeff(), 1e-15) << "s = " << s;
  }
  // The next period starts where this one ended; holding the same command continues the same curve.
  rotors.end_period(dt);
  rotors.begin_period(command);
  const InputVector expected = command + (InputVector::Constant(F0) - command) * std::exp(-(dt + 0.03) / tau);
  EXPECT_LT((rotors.force(0.03) - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Rotors, ClimbUnderALaggedStepIsTheIntegralOfTheForce) {
  // Level, from rest, all four rotors stepped from F0 to c: m dvz/dt = 4 F(s) - m g with
  // F(s) = c + (F0 - c) exp(-s / tau), so vz(T) = [4 c T + 4 (F0 - c) tau (1 - exp(-T / tau))] / m - g T.
  const auto prm = params();
  const double tau = 0.04, T = 0.1, F0 = prm.hover_force(), c = 1.3 * prm.hover_force();
  Rotors rotors(tau, 0.0, 10.0, InputVector::Constant(F0), Random(1));
  rotors.begin_period(InputVector::Constant(c));
  const PlantState x1 = simulate_period(prm, hover_state(Vector3::Zero()), rotors, Vector3::Zero(), T, 100);
  const double vz = (4.0 * c * T + 4.0 * (F0 - c) * tau * (1.0 - std::exp(-T / tau))) / prm.mass - prm.gravity * T;
  EXPECT_NEAR(x1(plant_index::kVz), vz, 1e-10);
  // Without the lag the vehicle climbs faster: the lag is what makes the difference.
  const PlantState ideal = simulate_period(prm, hover_state(Vector3::Zero()), InputVector::Constant(c), Vector3::Zero(), T, 50);
  EXPECT_GT(ideal(plant_index::kVz) - x1(plant_index::kVz), 0.1 * ideal(plant_index::kVz));
}

TEST(Rotors, NoiseIsZeroMeanWithItsStdHeldOverThePeriodAndSeeded) {
  const double std_N = 0.05;
  Rotors rotors(0.0, std_N, 10.0, InputVector::Constant(1.0), Random(42));
  Rotors again(0.0, std_N, 10.0, InputVector::Constant(1.0), Random(42));
  double sum = 0.0, sum_sq = 0.0;
  constexpr int kPeriods = 20000;
  for (int k = 0; k < kPeriods; ++k) {
    rotors.begin_period(InputVector::Constant(1.0));
    again.begin_period(InputVector::Constant(1.0));
    ASSERT_EQ(rotors.force(0.0), again.force(0.0));
    ASSERT_EQ(rotors.force(0.0), rotors.force(0.07));  // held over the period
    for (int i = 0; i < kInputs; ++i) {
      const double n = rotors.force(0.0)(i) - 1.0;
      sum += n, sum_sq += n * n;
    }
    rotors.end_period(0.1);
    again.end_period(0.1);
  }
  const double n = 4.0 * kPeriods, mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * std_N / std::sqrt(n));
  EXPECT_NEAR(sd, std_N, 0.02 * std_N);
}

TEST(Rotors, AppliedForceStaysWithinZeroAndTheMaximum) {
  Rotors rotors(0.0, 1.0, 2.0, InputVector::Zero(), Random(3));
  for (int k = 0; k < 2000; ++k) {
    rotors.begin_period(InputVector(0.0, 2.0, 0.1, 1.9));
    const InputVector F = rotors.force(0.0);
    ASSERT_GE(F.minCoeff(), 0.0);
    ASSERT_LE(F.maxCoeff(), 2.0);
    rotors.end_period(0.1);
  }
}

TEST(Rotors, IdealRotorsGiveTheIdealPlantExactly) {
  const auto prm = params();
  PlantState x = hover_state(Vector3(1.0, 2.0, 3.0));
  x(plant_index::kVx) = 0.4, x(plant_index::kPhi) = 0.1, x(plant_index::kQ) = -0.2;
  const InputVector F(1.0, 1.2, 1.1, 0.9);
  Rotors rotors(0.0, 0.0, 10.0, InputVector::Zero(), Random(1));
  ASSERT_TRUE(rotors.ideal());
  rotors.begin_period(F);
  EXPECT_EQ(simulate_period(prm, x, rotors, Vector3(0.1, 0.0, 0.0), 0.1, 10),
            simulate_period(prm, x, F, Vector3(0.1, 0.0, 0.0), 0.1, 10));
}

}  // namespace
