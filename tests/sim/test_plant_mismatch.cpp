// A plant that differs from the model (plant.vehicle.*, plant.rotor_*): in a constant wind, with
// no noise, the offset-free loop settles the heavier, lagging plant at the goal in the plant's own
// hover equilibrium, and books the thrust the model lacks as a vertical wind.
#include <gtest/gtest.h>

#include <cmath>

#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"

using namespace quadmpc;

namespace {

constexpr const char* kObstacleFree =
    "duration: 20\n"
    "goal: {position: [5.0, 2.0, 1.5]}\n"
    "wind: {acceleration: [1.0, -0.6, 0.3]}\n";

sim::RunResult run(const std::vector<std::string>& sets) {
  const Scenario s = load_scenario_string(kObstacleFree, "mismatch.yaml", sets);
  return sim::run_closed_loop(s, sim::design_controller(s));
}

TEST(PlantMismatch, HeavierLaggingPlantSettlesInItsOwnHoverEquilibrium) {
  const double m_model = VehicleParams{}.mass, m_plant = 1.2 * m_model, g = 9.81;
  const Vector3 a(1.0, -0.6, 0.3);
  const auto r = run({"plant.vehicle.mass=" + std::to_string(m_plant),
                      "plant.vehicle.inertia=[6.3128e-3,6.3128e-3,11.4413e-3]", "plant.rotor_time_constant=0.03"});
  ASSERT_TRUE(r.summary.reached_goal);
  EXPECT_EQ(r.summary.solver_failures, 0);
  EXPECT_LT(r.summary.steady_state_error, 1e-3);  // [m]
  const sim::LogRow& last = r.log.back();
  // The plant at rest: its thrust carries its own weight against gravity and the wind,
  // F1 + ... + F4 = m_plant |g e_z - a|, with no torque (four equal forces).
  const double thrust = last.F.sum();
  EXPECT_NEAR(thrust, m_plant * (Vector3(0, 0, g) - a).norm(), 1e-4 * thrust);
  EXPECT_LT(last.F.maxCoeff() - last.F.minCoeff(), 1e-5);
  // The model's steady state, 0 = (F1 + ... + F4 - m_model g) / m_model + d_z: the estimated
  // vertical wind is the thrust the model does not know it needs (tilt compensation is off).
  EXPECT_NEAR(last.d_hat(2), g - thrust / m_model, 1e-4);
  EXPECT_LT(last.d_hat(2), -1.0);  // about -0.2 g: not the true 0.3 m/s^2
  // And horizontally 0 = g theta + d_x, 0 = -g phi + d_y at the measured (here exact) tilt: the
  // estimate is the model's steady state, whatever the plant's yaw (which the paper model does not
  // control) makes of the true wind's direction in the body axes.
  EXPECT_NEAR(last.d_hat(0), -g * last.x_hat(state_index::kTheta), 1e-6);
  EXPECT_NEAR(last.d_hat(1), g * last.x_hat(state_index::kPhi), 1e-6);
}

TEST(PlantMismatch, ThePlantsKeysReachThePlantAndOnlyThePlant) {
  // Same design (vehicle.* unchanged), different flights: the plant flies its own body.
  const auto model = run({"duration=3"});
  const auto heavy = run({"duration=3", "plant.vehicle.mass=0.6"});
  const auto lag = run({"duration=3", "plant.rotor_time_constant=0.05"});
  const auto noisy = run({"duration=3", "plant.rotor_force_std=0.01"});
  EXPECT_NE(model.log.back().x_true, heavy.log.back().x_true);
  EXPECT_NE(model.log.back().x_true, lag.log.back().x_true);
  EXPECT_NE(model.log.back().x_true, noisy.log.back().x_true);
  // The first step's command is the same: the controller does not know the plant.
  EXPECT_EQ(model.log.front().F, heavy.log.front().F);
  // Same seed, same rotor noise.
  EXPECT_EQ(noisy.log.back().x_true, run({"duration=3", "plant.rotor_force_std=0.01"}).log.back().x_true);
}

}  // namespace
