// The obstacle planner against the geometry it wires together: the same tilt stream through
// convexify, the switch test and the projection done by hand; the frozen region; the terminal
// level against largest_terminal_level on the frozen rows; the regions along a horizon.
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
    const planner::Plan& plan = planner.plan(p);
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
  const planner::Plan& first = planner.plan(t.s.goal_position.head<2>() - Eigen::Vector2d(0.5, 0.0));
  ASSERT_TRUE(first.stage2);
  EXPECT_TRUE(first.switched);
  EXPECT_EQ(first.goal_W, t.s.goal_position);
  std::vector<obstacles::Halfplane> frozen(first.regions.at(1)->begin(), first.regions.at(1)->end());
  // Far away the region would differ; frozen, it does not.
  const planner::Plan& later = planner.plan(Eigen::Vector2d(2.0, 1.0));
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
  const planner::Plan& plan = planner.plan(t.s.goal_position.head<2>() - Eigen::Vector2d(0.5, 0.0));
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

}  // namespace
}  // namespace quadmpc
