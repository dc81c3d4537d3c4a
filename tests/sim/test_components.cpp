// The components chosen by name in a whole flight: the ground-truth estimator's error is zero,
// the lqr controller flies without solving a QP, and the default components give the paper's
// closed loop.
#include <gtest/gtest.h>

#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"

using namespace quadmpc;

namespace {
sim::RunResult run_paper(const std::vector<std::string>& sets) {
  const Scenario s = load_scenario_string(default_scenario_yaml(), "paper.yaml", sets);
  return sim::run_closed_loop(s, sim::design_controller(s));
}
}  // namespace

TEST(Components, GroundTruthEstimatorHasNoEstimationError) {
  const auto r = run_paper({"observer.type=ground_truth", "noise.position_std=0.05", "noise.other_std=0.001",
                            "wind.acceleration=[0.6,-0.5,0.1]", "duration=10"});
  EXPECT_EQ(r.summary.state_estimate_rmse, 0.0);
  EXPECT_EQ(r.summary.position_estimate_rmse, 0.0);
  EXPECT_EQ(r.summary.disturbance_estimate_error, 0.0);
  ASSERT_TRUE(r.summary.disturbance_converged_time.has_value());
  EXPECT_EQ(*r.summary.disturbance_converged_time, 0.0);
  EXPECT_EQ(r.summary.collisions, 0);
  for (const auto& row : r.log) EXPECT_EQ(row.d_hat, row.d_true);
}

TEST(Components, LqrControllerFliesTheForestWithoutAQp) {
  const auto r = run_paper({"controller.type=lqr"});
  EXPECT_EQ(r.summary.fallbacks, 0);
  EXPECT_EQ(r.summary.solver_failures, 0);
  for (const auto& row : r.log) {
    EXPECT_EQ(row.input_source, mpc::InputSource::kLqr);
    EXPECT_EQ(row.solver_iterations, 0);
    EXPECT_TRUE(row.F.allFinite());
  }
  // The MPC's log is not the LQR's: the choice reaches the loop.
  const auto mpc = run_paper({"duration=3"});
  const auto lqr = run_paper({"controller.type=lqr", "duration=3"});
  EXPECT_NE(mpc.log.back().x_true, lqr.log.back().x_true);
}

TEST(Components, HoverFiguresAreTheRmsOverTheLastFiveSecondsOfTheLog) {
  const auto r = run_paper({"observer.design=kalman", "noise.position_std=0.05", "noise.other_std=0.001",
                            "wind.acceleration=[0.6,-0.5,0.1]"});
  const Scenario s = default_scenario();
  const std::size_t window = 50;  // 5 s at dt = 0.1 s
  ASSERT_GT(r.log.size(), window);
  double pos = 0.0, wind = 0.0;
  for (std::size_t k = r.log.size() - window; k < r.log.size(); ++k) {
    pos += (r.log[k].x_true.head<3>() - s.goal_position).squaredNorm();
    wind += (r.log[k].d_hat - r.log[k].d_true).squaredNorm();
  }
  EXPECT_DOUBLE_EQ(r.summary.tail_window_s, 5.0);
  EXPECT_DOUBLE_EQ(r.summary.hover_position_error_rms, std::sqrt(pos / window));
  EXPECT_DOUBLE_EQ(r.summary.wind_estimate_error_rms, std::sqrt(wind / window));
  EXPECT_TRUE(r.summary.reached_goal);
  EXPECT_EQ(r.summary.collisions, 0);
}
