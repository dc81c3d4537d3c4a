// Every shipped scenario, whole flight, with both QP backends (issue "Speed", closed-loop
// check): the same outcome, goal reached or not, the same collision count, final position errors
// within 1e-3 m of each other, and no solver failure with either.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"

using namespace quadmpc;

namespace {

std::vector<std::string> shipped() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(QUADMPC_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class BackendsAgree : public ::testing::TestWithParam<std::string> {};

TEST_P(BackendsAgree, SameOutcomeWithRiccatiAndIpopt) {
  const std::string path = std::string(QUADMPC_SOURCE_DIR) + "/scenarios/" + GetParam() + ".yaml";
  const Scenario r_s = load_scenario_file(path, {"controller.solver=riccati"});
  const Scenario i_s = load_scenario_file(path, {"controller.solver=ipopt"});
  const sim::Summary r = sim::run_scenario(r_s).summary;  // the design of its controller.model
  const sim::Summary i = sim::run_scenario(i_s).summary;
  EXPECT_EQ(r.reached_goal, i.reached_goal);
  EXPECT_EQ(r.collisions, i.collisions);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_NEAR(r.final_position_error, i.final_position_error, 1e-3);
  EXPECT_EQ(r.solver_failures, 0);
  EXPECT_EQ(i.solver_failures, 0);
  std::printf("  %-22s goal %d/%d  final error %.2e / %.2e m  loop %.3f / %.3f s (riccati / ipopt)\n",
              GetParam().c_str(), r.reached_goal, i.reached_goal, r.final_position_error,
              i.final_position_error, r.wall_time_s, i.wall_time_s);
}

INSTANTIATE_TEST_SUITE_P(Shipped, BackendsAgree, ::testing::ValuesIn(shipped()),
                         [](const auto& info) { return info.param; });

}  // namespace
