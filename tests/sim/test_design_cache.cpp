// The controller design shared by the flights of a sweep: the shared part depends on nothing
// design_key leaves out, a flight designed from a shared part is the fresh design field for
// field, and it flies the same log.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "quadmpc/common/error.hpp"
#include "quadmpc/io/files.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/design_cache.hpp"

using namespace quadmpc;

namespace {

Scenario random_forest(std::uint64_t seed, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = extra;
  sets.push_back("seed=" + std::to_string(seed));
  return load_scenario_file(std::string(QUADMPC_SOURCE_DIR) + "/scenarios/random_forest.yaml", sets);
}

/// log.csv text with the wall-clock column zeroed.
std::string log_text(sim::RunResult r) {
  for (auto& row : r.log) row.solve_time_ms = 0.0;
  return sim::log_csv(r);
}

template <int NX>
void expect_same_design(const sim::BasicControllerDesign<NX>& a, const sim::BasicControllerDesign<NX>& b) {
  EXPECT_EQ(a.discrete.A, b.discrete.A);
  EXPECT_EQ(a.discrete.B, b.discrete.B);
  EXPECT_EQ(a.discrete.Bd, b.discrete.Bd);
  EXPECT_EQ(a.Q, b.Q);
  EXPECT_EQ(a.R, b.R);
  EXPECT_EQ(a.dare.P, b.dare.P);
  EXPECT_EQ(a.dare.K, b.dare.K);
  EXPECT_EQ(a.observer.L, b.observer.L);
  EXPECT_EQ(a.process_covariance, b.process_covariance);
  EXPECT_EQ(a.measurement_covariance, b.measurement_covariance);
  EXPECT_EQ(a.x_lb, b.x_lb);
  EXPECT_EQ(a.x_ub, b.x_ub);
  EXPECT_EQ(a.u_lb, b.u_lb);
  EXPECT_EQ(a.u_ub, b.u_ub);
  EXPECT_EQ(a.inflation, b.inflation);
  EXPECT_EQ(a.terminal_at_goal.c_max, b.terminal_at_goal.c_max);
  EXPECT_EQ(a.terminal_at_goal.binding, b.terminal_at_goal.binding);
  EXPECT_EQ(a.terminal_level, b.terminal_level);
}

}  // namespace

TEST(DesignCache, FlightsOfOneDesignShareItAndFlyTheFreshDesignsLog) {
  sim::DesignCache cache;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {  // four forests, goals and winds
    const Scenario s = random_forest(seed, {"duration=6"});
    const auto fresh = sim::design_controller(s);
    const auto shared = cache.design<kStates>(s);
    expect_same_design(fresh, shared);
    EXPECT_EQ(log_text(sim::run_closed_loop(s, fresh)), log_text(sim::run_closed_loop(s, shared))) << "seed " << seed;
  }
  EXPECT_EQ(cache.computed(), 1u);
  EXPECT_EQ(cache.reused(), 3u);
  // The forests did differ, so the flights' own part did too.
  EXPECT_NE(random_forest(1).goal_position, random_forest(2).goal_position);
  EXPECT_NE(random_forest(1).obstacles[0].cx, random_forest(2).obstacles[0].cx);
}

TEST(DesignCache, TheKeyKeepsWhatTheSharedDesignReadsAndDropsTheFlightsOwnKeys) {
  const Scenario base = random_forest(1);
  // The keys of one flight: a different value, the same key and the same shared design.
  for (const std::vector<std::string>& flight : std::vector<std::vector<std::string>>{
           {"seed=7"}, {"duration=9"}, {"name=other"}, {"start.position=[0,1,1.5]"}, {"goal.tolerance=0.2"},
           {"wind.acceleration=[0.3,0.2,0.1]"}, {"plant.vehicle.mass=1.1"}, {"plant.rotor_time_constant=0.02"}}) {
    const Scenario s = random_forest(1, flight);
    EXPECT_EQ(sim::design_key(s), sim::design_key(base)) << flight[0];
    expect_same_design(sim::shared_design(base), sim::shared_design(s));
  }
  // The design's inputs: a different value, a different key.
  for (const std::vector<std::string>& design : std::vector<std::vector<std::string>>{
           {"vehicle.mass=1.1"}, {"gravity=9.7"}, {"controller.dt=0.05"}, {"controller.weights.input=2"},
           {"controller.max_tilt=0.3"}, {"controller.obstacle_margin=0.2"}, {"noise.position_std=0.01"},
           {"observer.design=kalman"}, {"controller.stage2.terminal_level=0.005"}}) {
    const Scenario s = random_forest(1, design);
    EXPECT_NE(sim::design_key(s), sim::design_key(base)) << design[0];
  }
  // The full model linearises at the goal's yaw: the yaw is a design input there.
  const std::vector<std::string> full{"controller.model=full"};
  auto with = [&](std::string kv) {
    auto sets = full;
    sets.push_back(std::move(kv));
    return random_forest(1, sets);
  };
  EXPECT_NE(sim::design_key(with("goal.yaw=0.3")), sim::design_key(with("goal.yaw=0")));
  const Scenario a = with("goal.yaw=0.3"), b = with("seed=3");
  EXPECT_NE(sim::shared_design<kFullStates>(a).discrete.A, sim::shared_design<kFullStates>(b).discrete.A);
}

TEST(DesignCache, AFlightsOwnDesignErrorIsItsOwnAndNotKept) {
  sim::DesignCache cache;
  // A terminal level above this forest's c_max at its goal: the flight's own part fails.
  const Scenario ok = random_forest(1), bad = random_forest(1, {"controller.stage2.terminal_level=1e6"});
  std::string fresh_error, cached_error;
  try { sim::design_controller(bad); } catch (const InputError& e) { fresh_error = e.what(); }
  try { cache.design<kStates>(bad); } catch (const InputError& e) { cached_error = e.what(); }
  EXPECT_FALSE(fresh_error.empty());
  EXPECT_EQ(cached_error, fresh_error);
  // The other design is untouched by the failure.
  expect_same_design(cache.design<kStates>(ok), sim::design_controller(ok));
}

TEST(DesignCache, ThreadsDesigningAtOnceGetTheFreshDesigns) {
  sim::DesignCache cache(2);  // fewer entries than designs: evictions while threads use them
  std::vector<Scenario> scenarios;
  for (const char* w : {"1", "2", "3"})
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      scenarios.push_back(random_forest(seed, {std::string("controller.weights.input=") + w}));
  std::vector<sim::ControllerDesign> fresh;
  for (const auto& s : scenarios) fresh.push_back(sim::design_controller(s));
  std::vector<std::thread> threads;
  std::vector<std::vector<sim::ControllerDesign>> got(2);
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep)
        for (const auto& s : scenarios) got[t].push_back(cache.design<kStates>(s));
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 2; ++t)
    for (std::size_t i = 0; i < got[t].size(); ++i) expect_same_design(got[t][i], fresh[i % scenarios.size()]);
  EXPECT_EQ(cache.computed() + cache.reused(), 2u * 3u * scenarios.size());
  EXPECT_GE(cache.computed(), 3u);
}
