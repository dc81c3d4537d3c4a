// Acceptance of the closed loop on the shipped scenarios (issue "The closed loop"), and the
// determinism of a run. Each test runs a whole scenario (the default backend, riccati).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "quadmpc/model/attitude_compensation.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"

using namespace quadmpc;

namespace {
std::string scenario_path(const std::string& name) {
  return std::string(QUADMPC_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}
sim::RunResult run(const std::string& name, const std::vector<std::string>& sets = {}) {
  const Scenario s = load_scenario_file(scenario_path(name), sets);
  return sim::run_closed_loop(s, sim::design_controller(s));
}
sim::RunResult run_full(const std::string& name, const std::vector<std::string>& sets) {
  const Scenario s = load_scenario_file(scenario_path(name), sets);
  return sim::run_closed_loop(s, sim::design_controller<kFullStates>(s));
}
double max_abs(const sim::RunResult& r, int state) {
  double m = 0.0;
  for (const auto& row : r.log) m = std::max(m, std::abs(row.x_true(state)));
  return m;
}
}  // namespace

TEST(ClosedLoop, PaperForestWithoutDisturbance) {
  const auto r = run("paper");
  const auto& s = r.summary;
  EXPECT_TRUE(s.reached_goal);
  EXPECT_LT(s.final_position_error, 0.05);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_GT(s.min_clearance, 0.0);
  EXPECT_LE(s.max_tilt, 0.5);
  EXPECT_LT(s.max_yaw, 0.05);
  EXPECT_EQ(s.fallbacks, 0);
  EXPECT_TRUE(s.stage2_start_time.has_value());
  // The summary agrees with the log it was computed from.
  EXPECT_DOUBLE_EQ(s.max_yaw, max_abs(r, plant_index::kPsi));
  double cost = 0.0;  // the integral of the squared distance to the goal, from the log's states
  for (const auto& row : r.log) {
    EXPECT_TRUE(row.F.allFinite());
    EXPECT_GE(row.F.minCoeff(), 0.0);
    cost += 0.1 * (row.x_true.head<3>() - Vector3(10.0, 0.0, 1.0)).squaredNorm();
  }
  EXPECT_NEAR(s.tracking_cost, cost, 1e-9 * cost);
  EXPECT_GT(s.tracking_cost, 100.0 * 0.1);  // [m^2 s] at least the first step's 10 m away
}

TEST(ClosedLoop, PaperForestWithWindAndNoise) {
  const auto r = run("paper_wind_noise");
  const auto& s = r.summary;
  EXPECT_TRUE(s.reached_goal);
  EXPECT_EQ(s.collisions, 0);
  ASSERT_TRUE(s.disturbance_converged_time.has_value());
  EXPECT_LE(*s.disturbance_converged_time, 5.0);  // within 10 % of the wind from then on
  // Check that from the log, independently of the summary's bookkeeping.
  for (const auto& row : r.log) {
    if (row.t >= *s.disturbance_converged_time) {
      EXPECT_LE((row.d_hat - row.d_true).norm(), 0.1 * row.d_true.norm()) << row.t;
    }
  }
}

TEST(ClosedLoop, ConstantWindIsRejectedWithoutOffset) {
  const auto r = run("constant_wind");
  EXPECT_TRUE(r.summary.reached_goal);
  EXPECT_LT(r.summary.steady_state_error, 0.01);  // over the last 2 s
  // The target selector tilts against the wind: theta_r = -a_x/g, phi_r = a_y/g.
  const auto& last = r.log.back();
  EXPECT_NEAR(last.x_ref(state_index::kTheta), -last.d_hat.x() / 9.81, 1e-3);
  EXPECT_NEAR(last.x_ref(state_index::kPhi), last.d_hat.y() / 9.81, 1e-3);
}

TEST(ClosedLoop, RandomTiltResolvesTheAlignedDeadlock) {
  const auto with_tilt = run("aligned");
  EXPECT_TRUE(with_tilt.summary.reached_goal);
  EXPECT_EQ(with_tilt.summary.collisions, 0);
  // Without the tilt the drone stops in front of the obstacle: the tilt is what resolves it.
  const auto without = run("aligned", {"controller.random_tilt=0"});
  EXPECT_FALSE(without.summary.reached_goal);
  EXPECT_EQ(without.summary.collisions, 0);
}

TEST(ClosedLoop, GoalCloseBehindAnObstacle) {
  const auto r = run("goal_behind_obstacle");
  EXPECT_TRUE(r.summary.reached_goal);
  EXPECT_EQ(r.summary.collisions, 0);
  EXPECT_LT(r.summary.final_position_error, 0.05);
}

TEST(ClosedLoop, MovingCylindersAreDodgedByBothControllers) {
  // A cylinder crossing the path and one coming head-on at 0.4 m/s: the halfplanes predicted
  // stage by stage keep the vehicle out of their way; then it reaches the goal.
  for (const char* name : {"moving_crossing", "moving_head_on"}) {
    for (const std::vector<std::string>& controller :
         {std::vector<std::string>{}, std::vector<std::string>{"controller.type=nmpc", "controller.model=full"}}) {
      const auto r = sim::run_scenario(load_scenario_file(scenario_path(name), controller));
      const std::string which = std::string(name) + (controller.empty() ? " (mpc)" : " (nmpc)");
      EXPECT_TRUE(r.summary.reached_goal) << which;
      EXPECT_EQ(r.summary.collisions, 0) << which;
      EXPECT_GT(r.summary.min_clearance, 0.1) << which;
      EXPECT_EQ(r.summary.solver_failures, 0) << which;
      // The cylinders did come near: the clearance is not that of an empty sky.
      EXPECT_LT(r.summary.min_clearance, 1.0) << which;
    }
  }
}

TEST(ClosedLoop, AttitudeCompensationHoldsTheYawOnTheAggressiveClimb) {
  // The climb from (0, 0, 1) to (4, -3, 2) rolls and pitches at once: with the hover model's
  // rotation the Euler kinematics turn the vehicle by 0.06 rad; with the compensation the yaw
  // the full model regulates is the vehicle's (0.0064 rad measured; issue target 0.01 rad).
  const auto with = run_full("yaw_climb", {"duration=6", "controller.attitude_compensation=true"});
  const auto without = run_full("yaw_climb", {"duration=6", "controller.attitude_compensation=false"});
  EXPECT_TRUE(with.summary.reached_goal);
  EXPECT_TRUE(without.summary.reached_goal);
  EXPECT_LE(with.summary.max_yaw, 0.01);
  EXPECT_GT(without.summary.max_yaw, 0.04);
  // The observer is given the Euler rates (the climb has no sensor noise): those of the truth.
  for (const auto& row : with.log) {
    const Vector3 eta = row.x_true.segment<3>(plant_index::kPhi);
    const Vector3 eta_dot = model::euler_rates(eta, row.x_true.segment<3>(plant_index::kP));
    EXPECT_NEAR(row.y(state_index::kPhiDot), eta_dot(0), 1e-12) << row.t;
    EXPECT_NEAR(row.y(state_index::kThetaDot), eta_dot(1), 1e-12) << row.t;
  }
}

TEST(ClosedLoop, SameScenarioAndSeedGiveTheSameLog) {
  const Scenario s = load_scenario_file(scenario_path("paper_wind_noise"), {"duration=4"});
  const auto d = sim::design_controller(s);
  auto a = sim::run_closed_loop(s, d), b = sim::run_closed_loop(s, d);
  for (auto* r : {&a, &b})
    for (auto& row : r->log) row.solve_time_ms = 0.0;  // the only wall-clock column
  EXPECT_EQ(sim::log_csv(a), sim::log_csv(b));
  // A different seed changes the noise.
  const Scenario s2 = load_scenario_file(scenario_path("paper_wind_noise"), {"duration=4", "seed=8"});
  auto c = sim::run_closed_loop(s2, sim::design_controller(s2));
  for (auto& row : c.log) row.solve_time_ms = 0.0;
  EXPECT_NE(sim::log_csv(a), sim::log_csv(c));
}

TEST(ClosedLoop, TheProfileAccountsForTheFlight) {
  // aligned: stage 1 then stage 2, no terminal relaxation, so every step solves once and the
  // profile's solver part is the log's solve times added up; each part is nonnegative.
  const Scenario s = load_scenario_file(scenario_path("aligned"), {"duration=12"});
  const auto r = sim::run_closed_loop(s, sim::design_controller(s));
  ASSERT_EQ(r.summary.terminal_relaxed_steps, 0);
  double logged = 0.0;
  for (const auto& row : r.log) logged += 1e-3 * row.solve_time_ms;
  const sim::LoopProfile& p = r.profile;
  EXPECT_DOUBLE_EQ(p.solver, logged);
  // The loop's parts (the summary comes after wall_time_s is read) tile [start, end of the loop].
  const double parts[] = {p.setup, p.wind, p.observer, p.planner, p.target, p.solver, p.controller, p.plant, p.logging};
  double sum = 0.0;
  for (double v : parts) {
    EXPECT_GE(v, 0.0);
    sum += v;
  }
  EXPECT_GE(p.summary, 0.0);
  EXPECT_GT(p.solver, 0.0);
  EXPECT_GT(p.plant, 0.0);
  EXPECT_LE(sum, r.summary.wall_time_s + 1e-9);
  EXPECT_GT(sum, 0.9 * r.summary.wall_time_s);
}

TEST(ClosedLoop, ResolvedScenarioReproducesTheRun) {
  const Scenario s = load_scenario_file(scenario_path("paper_wind_noise"), {"duration=3"});
  const Scenario back = load_scenario_string(to_yaml(s), "resolved");
  EXPECT_TRUE(back == s);
  auto a = sim::run_closed_loop(s, sim::design_controller(s));
  auto b = sim::run_closed_loop(back, sim::design_controller(back));
  for (auto* r : {&a, &b})
    for (auto& row : r->log) row.solve_time_ms = 0.0;
  EXPECT_EQ(sim::log_csv(a), sim::log_csv(b));
}

TEST(ClosedLoop, LogHasUniqueColumnsAndIncreasingTime) {
  const auto& cols = sim::log_columns();
  std::set<std::string> unique(cols.begin(), cols.end());
  EXPECT_EQ(unique.size(), cols.size());
  for (const char* required : {"t", "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r",
                               "d_x", "d_y", "d_z", "dhat_x", "dhat_y", "dhat_z", "F1", "F2", "F3", "F4",
                               "stage", "clearance", "solver_status", "solver_iterations", "solve_time_ms"})
    EXPECT_TRUE(unique.count(required)) << required;
  const Scenario s = load_scenario_file(scenario_path("paper"), {"duration=2"});
  const auto r = sim::run_closed_loop(s, sim::design_controller(s));
  ASSERT_EQ(r.log.size(), 20u);
  for (std::size_t k = 1; k < r.log.size(); ++k) EXPECT_GT(r.log[k].t, r.log[k - 1].t);
  const std::string csv = sim::log_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
}

TEST(ClosedLoop, InjectedSolverFaultsAreCaughtAndTheDroneStillAvoidsTheObstacles) {
  // The whole flight with a mixture of faults; each kind alone over the first 8 s.
  for (const std::string mode : {"mixed", "nan", "wrong_size", "fail"}) {
    const bool whole = mode == "mixed";
    const auto r = run("paper", {"controller.fault_injection.fraction=0.3", "controller.fault_injection.mode=" + mode,
                                 whole ? "duration=30" : "duration=8"});
    const auto& s = r.summary;
    const int steps = whole ? 300 : 80;
    EXPECT_EQ(s.collisions, 0) << mode;
    EXPECT_GT(s.injected_faults, steps / 6) << mode;  // about 30 % of the solves
    EXPECT_LT(s.injected_faults, steps / 2) << mode;
    EXPECT_GE(s.solver_failures, s.injected_faults) << mode;  // every injected fault is caught
    EXPECT_GE(s.fallbacks, 1) << mode;
    for (const auto& row : r.log) {
      ASSERT_TRUE(row.F.allFinite()) << mode << " t=" << row.t;
      ASSERT_GE(row.F.minCoeff(), 0.0);
    }
    if (whole) {
      EXPECT_TRUE(s.reached_goal);
    }
  }
}
