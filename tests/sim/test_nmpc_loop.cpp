// The nonlinear MPC in closed loop (controller.type: nmpc): the strong cross wind the linear MPC
// cannot hold, the paper forest, and a yawed climb, on the same plant and logs as the linear MPC.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadmpc/plant/quadrotor.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"

using namespace quadmpc;

namespace {

std::string scenario_path(const std::string& name) {
  return std::string(QUADMPC_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

sim::RunResult run_full(const std::string& name, std::vector<std::string> sets) {
  sets.push_back("controller.model=full");
  const Scenario s = load_scenario_file(scenario_path(name), sets);
  return sim::run_closed_loop(s, sim::design_controller<kFullStates>(s));
}

}  // namespace

TEST(NmpcLoop, HoldsTheNineMetrePerSecondSquaredCrossWind) {
  // Holding 9 m/s^2 across needs a roll of atan(9 / 9.81) = 0.74 rad, within max_tilt 0.9; the
  // linear model's trim a / g = 0.92 is not. The observer predicts with the nonlinear model, so
  // its wind estimate converges to the true wind and the offset vanishes.
  const auto r = run_full("constant_wind", {"controller.type=nmpc", "controller.max_tilt=0.9", "wind.acceleration=[0,9,0]"});
  const auto& s = r.summary;
  EXPECT_TRUE(s.reached_goal);
  EXPECT_EQ(s.solver_failures, 0);
  EXPECT_EQ(s.fallbacks, 0);
  EXPECT_LE(s.max_tilt, 0.9 + 1e-6);
  EXPECT_LT(s.steady_state_error, 0.01);  // [m], the last 2 s
  EXPECT_LT(s.disturbance_estimate_error, 1e-6);
  // At rest the roll is the nonlinear trim's.
  EXPECT_NEAR(r.log.back().x_true(plant_index::kPhi), std::atan(9.0 / 9.81), 1e-4);
}

TEST(NmpcLoop, FliesThePaperForestAndTheYawedClimb) {
  for (const std::string name : {"paper", "yaw_climb"}) {
    const auto r = run_full(name, {"controller.type=nmpc", "controller.attitude_compensation=false"});
    const auto& s = r.summary;
    EXPECT_TRUE(s.reached_goal) << name;
    EXPECT_EQ(s.collisions, 0) << name;
    EXPECT_EQ(s.solver_failures, 0) << name;
    EXPECT_EQ(s.fallbacks, 0) << name;
    EXPECT_LT(s.final_position_error, 0.01) << name;
  }
}

TEST(NmpcLoop, SameScenarioAndSeedSameLog) {
  const std::vector<std::string> sets = {"controller.type=nmpc", "controller.tilt_compensation=false", "duration=4"};
  const auto a = run_full("paper_wind_noise", sets), b = run_full("paper_wind_noise", sets);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    EXPECT_EQ(a.log[k].x_true, b.log[k].x_true) << k;
    EXPECT_EQ(a.log[k].F, b.log[k].F) << k;
  }
}

TEST(NmpcLoop, IpoptNlpReferenceEqualsTheConvergedSqpAndHoldsTheCrossWind) {
  // Step 0 of the cross wind (the same estimate, target and constraints for both): the SQP
  // iterated to convergence and Ipopt's NLP solution give the same first input.
  const std::vector<std::string> one_step = {"duration=0.1"};
  auto sqp = one_step, nlp = one_step;
  sqp.push_back("controller.nmpc.iterations=30");
  nlp.push_back("controller.nmpc.solver=ipopt");
  const auto a = run_full("nmpc_cross_wind", sqp), b = run_full("nmpc_cross_wind", nlp);
  ASSERT_EQ(a.log.size(), 1u);
  ASSERT_EQ(b.log.size(), 1u);
  EXPECT_EQ(a.log[0].input_source, mpc::InputSource::kOptimal);
  EXPECT_EQ(b.log[0].input_source, mpc::InputSource::kOptimal);
  EXPECT_LT((a.log[0].F - b.log[0].F).cwiseAbs().maxCoeff(), 1e-5) << a.log[0].F.transpose() << " vs " << b.log[0].F.transpose();
  // The reference flies the whole approach: the goal is held as by the RTI.
  const auto r = run_full("nmpc_cross_wind", {"duration=10", "controller.nmpc.solver=ipopt"});
  EXPECT_TRUE(r.summary.reached_goal);
  EXPECT_EQ(r.summary.solver_failures, 0);
  EXPECT_EQ(r.summary.fallbacks, 0);
  EXPECT_LT(r.summary.steady_state_error, 0.01);
}

TEST(NmpcLoop, ThePlantIsTheSameWhateverTheController) {
  // Every logged step replayed through the plant alone: the next logged state is the RK4 of the
  // logged state under the logged forces and wind, to the bit, for the linear and the nonlinear MPC.
  for (const std::string type : {"mpc", "nmpc"}) {
    const Scenario s = load_scenario_file(scenario_path("nmpc_forest"), {"duration=8", "controller.type=" + type,
                                                                         "controller.tilt_compensation=false"});
    const auto r = sim::run_closed_loop(s, sim::design_controller<kFullStates>(s));
    const auto prm = plant::QuadrotorParams::from(s.plant.vehicle, s.gravity);
    ASSERT_EQ(r.log.size(), 80u);
    for (std::size_t k = 0; k + 1 < r.log.size(); ++k) {
      const PlantState next = plant::simulate_period(prm, r.log[k].x_true, r.log[k].F, r.log[k].d_true, s.controller.dt,
                                                     s.plant.substeps);
      ASSERT_EQ(next, r.log[k + 1].x_true) << type << " step " << k;
    }
  }
}
