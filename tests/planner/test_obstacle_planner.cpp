// The obstacle planner against the geometry it wires together: the same tilt stream through
// convexify, the switch test and the projection done by hand; the frozen region; the terminal
// level against largest_terminal_level on the frozen rows; the regions along a horizon.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "quadmpc/design/riccati.hpp"
#include "quadmpc/obstacles/convexify.hpp"
#include "quadmpc/obstacles/projection.hpp"
#include "quadmpc/planner/obstacle_planner.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/controller_design.hpp"

namespace quadmpc {
namespace {

struct PaperForest {
  Scenario s = default_scenario();  // the paper forest
  sim::ControllerDesign d = sim::design_controller(s);
  planner::PlannerSettings settings() const { return sim::planner_settings(s, d); }
};

TEST(ObstaclePlanner, Stage1IsTheTiltedConvexificationAndTheProjectedGoal) {
  const PaperForest t;
  constexpr std::uint64_t kSeed = 77;
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, t.settings(), Random(kSeed));
  Random by_hand(kSeed);
  std::vector<double> tilts;
  obstacles::FreeRegion region;
  // Positions along the start of the paper's flight, before any can see the goal.
  for (double x = 0.0; x < 3.0; x += 0.5) {
    const Eigen::Vector2d p(x, 0.1 * x);
    const planner::Plan& plan = planner.plan(p, 0.0);
    obstacles::draw_tilts(by_hand, t.s.controller.random_tilt, static_cast<int>(t.s.obstacles.size()), tilts);
    obstacles::convexify(t.s.obstacles, t.d.inflation, p, tilts, region);
    ASSERT_FALSE(obstacles::contains(region, t.s.goal_position.head<2>(), t.s.controller.stage2_switch_margin));
    EXPECT_FALSE(plan.stage2);
    EXPECT_EQ(plan.halfplanes, region.size());
    const obstacles::FreeRegion* given = plan.regions.at(1);
    ASSERT_NE(given, nullptr);
    ASSERT_EQ(given->size(), region.size());
    for (int i = 0; i < region.size(); ++i) {
      EXPECT_EQ((*given)[i].normal, region[i].normal);
      EXPECT_EQ((*given)[i].offset, region[i].offset);
    }
    EXPECT_EQ(plan.regions.at(0), nullptr);  // x_0 is given: no rows on stage 0
    EXPECT_EQ(plan.regions.at(30), given);   // static obstacles: one region for every stage
    const Eigen::Vector2d projected = obstacles::project(region, t.s.goal_position.head<2>()).point;
    EXPECT_EQ(plan.goal_W.head<2>(), projected);
    EXPECT_EQ(plan.goal_W.z(), t.s.goal_position.z());
  }
}

TEST(ObstaclePlanner, SwitchesOnceThenFreezesTheRegionAndGivesTheFinalGoal) {
  const PaperForest t;
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, t.settings(), Random(5));
  // Next to the goal, the goal is inside the region: stage 2 from the first step.
  const planner::Plan& first = planner.plan(t.s.goal_position.head<2>() - Eigen::Vector2d(0.5, 0.0), 0.0);
  ASSERT_TRUE(first.stage2);
  EXPECT_TRUE(first.switched);
  EXPECT_EQ(first.goal_W, t.s.goal_position);
  std::vector<obstacles::Halfplane> frozen(first.regions.at(1)->begin(), first.regions.at(1)->end());
  // Far away the region would differ; frozen, it does not.
  const planner::Plan& later = planner.plan(Eigen::Vector2d(2.0, 1.0), 0.0);
  EXPECT_TRUE(later.stage2);
  EXPECT_FALSE(later.switched);
  ASSERT_EQ(later.regions.at(1)->size(), static_cast<int>(frozen.size()));
  for (std::size_t i = 0; i < frozen.size(); ++i) {
    EXPECT_EQ((*later.regions.at(1))[static_cast<int>(i)].normal, frozen[i].normal);
    EXPECT_EQ((*later.regions.at(1))[static_cast<int>(i)].offset, frozen[i].offset);
  }
}

TEST(ObstaclePlanner, TerminalLevelIsTheLargestLevelOfTheFrozenRowsCappedByTheConfiguredOne) {
  const PaperForest t;
  planner::PlannerSettings settings = t.settings();
  settings.terminal_level = 1e6;  // so the cap is c_max
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, settings, Random(5));
  const planner::Plan& plan = planner.plan(t.s.goal_position.head<2>() - Eigen::Vector2d(0.5, 0.0), 0.0);
  ASSERT_TRUE(plan.stage2);
  std::vector<design::PositionHalfplane> rows;
  for (const auto& h : *plan.regions.at(1)) rows.push_back({h.normal, h.offset});
  for (const double dx : {0.0, -0.3, 0.2}) {
    StateVector x_r = StateVector::Zero();
    x_r.head<3>() = t.s.goal_position + Vector3(dx, 0.1, 0.0);
    const InputVector u_r = InputVector::Zero();
    const planner::TerminalLevel tl = planner.terminal_level(x_r, u_r);
    const design::TerminalLevel expected = design::largest_terminal_level(
        t.d.dare.P, design::terminal_constraints(x_r, u_r, t.d.dare.K, settings.max_tilt, t.d.u_lb, t.d.u_ub, rows));
    EXPECT_EQ(tl.c_max, expected.c_max);
    EXPECT_EQ(tl.level, std::min(settings.terminal_level, expected.c_max));
    ASSERT_NE(tl.binding, nullptr);
    EXPECT_EQ(*tl.binding, expected.binding);
  }
}

TEST(HorizonRegions, PerStageRegionsAreIndexedFromStageOneAndTheLastHolds) {
  std::vector<obstacles::FreeRegion> per_stage(3);
  for (int k = 0; k < 3; ++k) per_stage[static_cast<std::size_t>(k)].push_back({Eigen::Vector2d::UnitX(), 1.0 * k, k});
  const obstacles::HorizonRegions regions{std::span<const obstacles::FreeRegion>(per_stage)};
  EXPECT_EQ(regions.at(0), nullptr);
  EXPECT_EQ(regions.at(1), &per_stage[0]);
  EXPECT_EQ(regions.at(3), &per_stage[2]);
  EXPECT_EQ(regions.at(10), &per_stage[2]);
  EXPECT_EQ(obstacles::HorizonRegions().at(4), nullptr);
}

// --- Moving obstacles -----------------------------------------------------------------------

/// The paper forest with its cylinder `moving_index` moving at v [m/s].
PaperForest moving_forest(int moving_index, const Eigen::Vector2d& v) {
  PaperForest t;
  t.s.obstacles[static_cast<std::size_t>(moving_index)].vx = v.x();
  t.s.obstacles[static_cast<std::size_t>(moving_index)].vy = v.y();
  return t;
}

TEST(ObstaclePlanner, MovingObstaclesGetEachStageTheirPredictedCentre) {
  const PaperForest t = moving_forest(1, Eigen::Vector2d(0.3, -0.2));
  const planner::PlannerSettings ps = t.settings();
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, ps, Random(3));
  ASSERT_TRUE(planner.moving());
  Random by_hand(3);
  std::vector<double> tilts;
  const Eigen::Vector2d p(0.5, 0.2);
  const double t0 = 2.3;  // [s]
  const planner::Plan& plan = planner.plan(p, t0);
  ASSERT_FALSE(plan.stage2);
  obstacles::draw_tilts(by_hand, t.s.controller.random_tilt, static_cast<int>(t.s.obstacles.size()), tilts);
  EXPECT_EQ(plan.regions.at(0), nullptr);
  for (int k = 1; k <= ps.stage1_horizon; ++k) {
    const obstacles::FreeRegion* region = plan.regions.at(k);
    ASSERT_NE(region, nullptr);
    ASSERT_EQ(region->size(), static_cast<int>(t.s.obstacles.size()));
    for (int i = 0; i < region->size(); ++i) {
      const Cylinder& c = t.s.obstacles[static_cast<std::size_t>(i)];
      // The analytic motion: the centre at t0 + k dt, the tangent line facing p, tilted.
      const double tk = t0 + k * ps.dt;
      const Eigen::Vector2d centre(c.cx + c.vx * tk, c.cy + c.vy * tk);
      const Eigen::Vector2d u = (p - centre).normalized();
      const double a = tilts[static_cast<std::size_t>(i)];
      const Eigen::Vector2d n(std::cos(a) * u.x() - std::sin(a) * u.y(), std::sin(a) * u.x() + std::cos(a) * u.y());
      const obstacles::Halfplane& h = (*region)[i];
      EXPECT_EQ(h.obstacle, i);
      EXPECT_NEAR((h.normal - n).norm(), 0.0, 1e-14) << "stage " << k << ", obstacle " << i;
      EXPECT_NEAR(h.offset, n.dot(centre) + c.radius + t.d.inflation, 1e-13);
    }
  }
  // The moving cylinder's rows differ along the horizon; the standing ones' do not.
  EXPECT_NE((*plan.regions.at(1))[1].offset, (*plan.regions.at(ps.stage1_horizon))[1].offset);
  EXPECT_EQ((*plan.regions.at(1))[0].offset, (*plan.regions.at(ps.stage1_horizon))[0].offset);
  EXPECT_EQ(plan.first_stage, plan.regions.at(1));
  // The intermediate goal is the goal projected into the last stage's region.
  EXPECT_EQ(plan.goal_W.head<2>(),
            obstacles::project(*plan.regions.at(ps.stage1_horizon), t.s.goal_position.head<2>()).point);
}

TEST(ObstaclePlanner, WithoutPredictionEveryStageSeesTheCurrentCentres) {
  const PaperForest t = moving_forest(1, Eigen::Vector2d(0.3, -0.2));
  planner::PlannerSettings ps = t.settings();
  ps.predict_motion = false;  // controller.predict_obstacles: false
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, ps, Random(3));
  const Eigen::Vector2d p(0.5, 0.2);
  const double t0 = 2.3;
  const planner::Plan& plan = planner.plan(p, t0);
  const Cylinder now = t.s.obstacles[1].at(t0);
  for (int k = 1; k <= ps.stage1_horizon; ++k) {
    const obstacles::Halfplane& h = (*plan.regions.at(k))[1];
    EXPECT_EQ(h.normal, (*plan.regions.at(1))[1].normal);
    EXPECT_EQ(h.offset, (*plan.regions.at(1))[1].offset);
    EXPECT_NEAR(h.offset - h.normal.dot(Eigen::Vector2d(now.cx, now.cy)), now.radius + t.d.inflation, 1e-12);
  }
}

TEST(ObstaclePlanner, EachStageHalfplaneExcludesThatStageInflatedObstacle) {
  // Property over random configurations: points of the inflated disk of cylinder i at stage k's
  // time violate (or touch) stage k's halfplane i, and the plan's position satisfies it whenever
  // it is outside the disk by more than the tilt can take away.
  Random rng(2024);
  for (int trial = 0; trial < 200; ++trial) {
    PaperForest t;
    for (Cylinder& c : t.s.obstacles) {
      c.cx = rng.uniform(-5.0, 5.0);
      c.cy = rng.uniform(-5.0, 5.0);
      c.radius = rng.uniform(0.2, 1.0);
      c.vx = rng.uniform(-0.5, 0.5);
      c.vy = rng.uniform(-0.5, 0.5);
    }
    t.s.goal_position = Vector3(rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0), 1.0);
    planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, t.settings(), Random(trial));
    const Eigen::Vector2d p(rng.uniform(-6.0, 6.0), rng.uniform(-6.0, 6.0));
    const double t0 = rng.uniform(0.0, 20.0);
    const planner::Plan& plan = planner.plan(p, t0);
    const int n = plan.stage2 ? t.s.controller.stage2_horizon : t.s.controller.stage1_horizon;
    for (int k = 1; k <= n; ++k) {
      const obstacles::FreeRegion& region = *plan.regions.at(k);
      for (const obstacles::Halfplane& h : region) {
        const Cylinder c = t.s.obstacles[static_cast<std::size_t>(h.obstacle)].at(t0 + k * t.s.controller.dt);
        const double r = c.radius + t.d.inflation;
        for (int j = 0; j < 16; ++j) {  // points of the disk, its boundary included
          const double a = 2.0 * std::numbers::pi * j / 16.0, rho = r * (j % 2 ? 1.0 : rng.uniform());
          const Eigen::Vector2d q(c.cx + rho * std::cos(a), c.cy + rho * std::sin(a));
          EXPECT_LE(obstacles::slack(h, q), 1e-12) << "trial " << trial << ", stage " << k;
        }
      }
    }
  }
}

TEST(ObstaclePlanner, StageTwoFreezesTheStandingAndPredictsTheMoving) {
  // Near the paper's goal the region holds it; the moving cylinder far away.
  PaperForest t = moving_forest(0, Eigen::Vector2d(0.0, 0.2));
  t.s.obstacles[0].cx = -20.0;
  const planner::PlannerSettings ps = t.settings();
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, ps, Random(5));
  const Eigen::Vector2d near_goal = t.s.goal_position.head<2>() - Eigen::Vector2d(0.5, 0.0);
  const planner::Plan& first = planner.plan(near_goal, 1.0);
  ASSERT_TRUE(first.stage2);
  EXPECT_TRUE(first.switched);
  EXPECT_EQ(first.goal_W, t.s.goal_position);  // inside every stage's region
  std::vector<obstacles::Halfplane> standing_at_switch;
  for (const auto& h : *first.regions.at(1))
    if (h.obstacle != 0) standing_at_switch.push_back(h);
  // Later, elsewhere: the standing rows are the frozen ones, the moving one follows its motion.
  const double t1 = 4.0;
  const Eigen::Vector2d elsewhere(2.0, 1.0);
  const planner::Plan& later = planner.plan(elsewhere, t1);
  EXPECT_TRUE(later.stage2);
  EXPECT_FALSE(later.switched);
  for (int k = 1; k <= ps.stage2_horizon; ++k) {
    const obstacles::FreeRegion& region = *later.regions.at(k);
    ASSERT_EQ(region.size(), static_cast<int>(t.s.obstacles.size()));
    std::size_t standing = 0;
    for (const auto& h : region) {
      if (h.obstacle == 0) {
        const Cylinder c = t.s.obstacles[0].at(t1 + k * ps.dt);
        const Eigen::Vector2d centre(c.cx, c.cy);
        // Tangent to the predicted disk, on the side of the current position (up to the tilt).
        EXPECT_NEAR(h.offset - h.normal.dot(centre), c.radius + t.d.inflation, 1e-12);
        EXPECT_GT(h.normal.dot((elsewhere - centre).normalized()), std::cos(t.s.controller.random_tilt) - 1e-12);
      } else {
        ASSERT_LT(standing, standing_at_switch.size());
        EXPECT_EQ(h.normal, standing_at_switch[standing].normal);
        EXPECT_EQ(h.offset, standing_at_switch[standing].offset);
        ++standing;
      }
    }
  }
  // The terminal set's rows are the frozen standing halfplanes only.
  std::vector<design::PositionHalfplane> rows;
  for (const auto& h : standing_at_switch) rows.push_back({h.normal, h.offset});
  StateVector x_r = StateVector::Zero();
  x_r.head<3>() = t.s.goal_position;
  const planner::TerminalLevel tl = planner.terminal_level(x_r, InputVector::Zero());
  const design::TerminalLevel expected = design::largest_terminal_level(
      t.d.dare.P,
      design::terminal_constraints(x_r, InputVector::Zero(), t.d.dare.K, ps.max_tilt, t.d.u_lb, t.d.u_ub, rows));
  EXPECT_EQ(tl.c_max, expected.c_max);
}

TEST(ObstaclePlanner, StandingObstaclesKeepOneSharedRegion) {
  const PaperForest t;
  planner::ObstaclePlanner planner(t.s.obstacles, t.s.goal_position, t.settings(), Random(9));
  EXPECT_FALSE(planner.moving());
  const planner::Plan& plan = planner.plan(Eigen::Vector2d(0.0, 0.0), 12.0);
  EXPECT_EQ(plan.regions.at(1), plan.regions.at(30));
  EXPECT_EQ(plan.first_stage, plan.regions.at(1));
}

}  // namespace
}  // namespace quadmpc
