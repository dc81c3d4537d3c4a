// The planner's step allocates nothing once built, with moving cylinders too (one region per
// stage, rebuilt every step): this executable counts malloc around the calls (support/
// count_mallocs.hpp; skipped under AddressSanitizer).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "quadmpc/planner/obstacle_planner.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "support/count_mallocs.hpp"

namespace quadmpc {
namespace {

TEST(NoAllocation, MovingObstaclePlannerStepDoesNotAllocate) {
#if !QUADMPC_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer";
#else
  Scenario s = default_scenario();  // the paper forest, two of its cylinders moving
  s.obstacles[0].vx = 0.2;
  s.obstacles[2].vy = -0.3;
  const sim::ControllerDesign d = sim::design_controller(s);
  planner::ObstaclePlanner planner(s.obstacles, s.goal_position, sim::planner_settings(s, d), Random(11));
  ASSERT_TRUE(planner.moving());
  const Eigen::Vector2d start = s.start_position.head<2>(), goal = s.goal_position.head<2>();
  StateVector x_r = StateVector::Zero();
  x_r.head<3>() = s.goal_position;
  (void)planner.plan(start, 0.0);  // the first step (nothing to size: built in the constructor)
  int stage2_steps = 0;
  long mallocs = 0;
  double sum = 0.0;
  for (int k = 1; k <= 200; ++k) {  // a straight line from the start to the goal, then a hover
    const double a = std::min(1.0, k / 100.0);
    const Eigen::Vector2d p = (1.0 - a) * start + a * goal;
    bool switched = false;
    {
      CountMallocs counter;
      const planner::Plan& plan = planner.plan(p, 0.1 * k);
      sum += plan.goal_W.x();
      switched = plan.switched;
      if (plan.stage2 && !switched) {
        sum += planner.terminal_level(x_r, InputVector::Zero()).level;
        ++stage2_steps;
      }
      mallocs += counter.count();
    }
    if (switched) sum += planner.terminal_level(x_r, InputVector::Zero()).level;  // builds the table once
  }
  EXPECT_EQ(mallocs, 0);
  EXPECT_GT(stage2_steps, 10);
  EXPECT_TRUE(std::isfinite(sum));
#endif
}

}  // namespace
}  // namespace quadmpc
