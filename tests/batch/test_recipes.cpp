// The shipped batch recipes, run for real on tiny sweeps: GNU parallel shards then merge (in
// the default suite), and a Slurm job array on a single-node cluster started for the test
// (opt-in: QUADMPC_TEST_SLURM=1, see scripts/batch/slurm_local.sh).
#include <gtest/gtest.h>

#include <cstdlib>

#include "batch/batch_test_util.hpp"

using namespace batch_test;

namespace {
const std::string kSweep = "--set duration=1 --set controller.stage1.horizon=5,10 --seeds 1..2";
}

TEST(Recipes, GnuParallelShardsMergeToTheUnshardedTable) {
  ASSERT_EQ(shell("command -v parallel").status, 0) << "GNU parallel is missing: scripts/setup.sh installs it";
  const fs::path whole = fresh_dir("recipe_whole"), sharded = fresh_dir("recipe_parallel");
  ASSERT_EQ(cli("sweep " + kSweep + " --jobs 2 --out " + whole.string()).status, 0);
  const Result r = shell("QUADMPC=" + std::string(QUADMPC_BINARY) + " " + source_path("scripts/batch/parallel_sweep.sh") +
                         " -n 3 " + sharded.string() + " -- " + kSweep);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("merged 3 shards: 4 runs, 0 failed"), std::string::npos) << r.out;
  EXPECT_EQ(without_wall_clock(sharded / "sweep.csv"), without_wall_clock(whole / "sweep.csv"));
  for (int k = 1; k <= 3; ++k) EXPECT_TRUE(fs::exists(sharded / ("shard-" + std::to_string(k)) / "sweep.json"));
  fs::remove_all(whole);
  fs::remove_all(sharded);
}

TEST(Recipes, MonteCarloAtScalePrintsItsFiguresAndTheReport) {
  // The recipe of the 10,000-flight Monte Carlo, on 6 short flights.
  const fs::path out = fresh_dir("recipe_scale");
  const Result r = shell(source_path("scripts/monte_carlo_scale.sh") + " -n 6 -b " + std::string(QUADMPC_BINARY) +
                         " -s 'duration=6' " + out.string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("flights 6: 6 ok, 0 errors"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("overhead ratio wall x jobs / sum = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("collisions 0 (in 0 flights); goal reached "), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "report" / "report.md"));
  EXPECT_FALSE(fs::exists(out / "runs" / rows(out / "sweep.csv")[1][0] / "log.csv"));  // summaries only
  fs::remove_all(out);
}

TEST(Recipes, KalmanHoverPrintsEachSeedBesideTheAveragingFloor) {
  const fs::path out = fresh_dir("recipe_kalman_hover");
  const Result r = shell(source_path("scripts/kalman_hover.sh") + " -n 2 -b " + std::string(QUADMPC_BINARY) +
                         " -s 'duration=8' " + out.string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("hover position error: median "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("averaging floor: median "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" of 2 seeds <= 0.006 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("goal reached: "), std::string::npos) << r.out;
  fs::remove_all(out);
}

TEST(Recipes, SlurmJobArrayOnALocalCluster) {
  const char* opt_in = std::getenv("QUADMPC_TEST_SLURM");
  if (!opt_in || std::string(opt_in) != "1") GTEST_SKIP() << "opt-in: QUADMPC_TEST_SLURM=1 (needs slurm-wlm and munge, root)";
  const Result r = shell("QUADMPC=" + std::string(QUADMPC_BINARY) + " " + source_path("scripts/batch/slurm_local.sh"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("slurm_local: merged table equals the unsharded one"), std::string::npos) << r.out << r.err;
}
