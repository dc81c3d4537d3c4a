// quadmpc sweep and merge: deterministic tables at any --jobs, resume after SIGKILL, shards,
// failing runs. Each sweep is tiny (1 s of flight, 2 to 6 runs) so the suite stays fast.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "batch/batch_test_util.hpp"
#include "quadmpc/app/sweep.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/common/error.hpp"

using namespace batch_test;

namespace {

// 2 horizons x 2 seeds = 4 runs of 1 s.
const std::string kSweep = "--set duration=1 --set controller.stage1.horizon=5,10 --seeds 1..2";

std::vector<std::string> finished_runs(const fs::path& dir) {
  std::vector<std::string> ids;
  if (!fs::exists(dir / "runs")) return ids;
  for (const auto& e : fs::directory_iterator(dir / "runs"))
    if (e.is_directory() && !e.path().filename().string().starts_with(".")) ids.push_back(e.path().filename());
  return ids;
}

/// Anything half-written: a run folder in progress or a temporary file of an atomic write.
bool has_tmp(const fs::path& dir) {
  for (const fs::path& d : {dir, dir / "runs"})
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with(".tmp-") || name.find(".tmp.") != std::string::npos) return true;
    }
  return false;
}

}  // namespace

TEST(SweepPlan, SplitsCommasOutsideBracketsAndQuotes) {
  using quadmpc::app::split_set_values;
  EXPECT_EQ(split_set_values("5,10,15"), (std::vector<std::string>{"5", "10", "15"}));
  EXPECT_EQ(split_set_values("[1,2,3]"), (std::vector<std::string>{"[1,2,3]"}));
  EXPECT_EQ(split_set_values("[1,2,3],[4,5,6]"), (std::vector<std::string>{"[1,2,3]", "[4,5,6]"}));
  EXPECT_EQ(split_set_values("{input: 0.1, angle: 2},{input: 1}"),
            (std::vector<std::string>{"{input: 0.1, angle: 2}", "{input: 1}"}));
  EXPECT_EQ(split_set_values("\"a, b\",'c,d'"), (std::vector<std::string>{"\"a, b\"", "'c,d'"}));
  EXPECT_EQ(split_set_values("[{center: [5, 1], radius: 0.5}]").size(), 1u);
}

TEST(SweepPlan, Fnv1a64KnownValues) {
  using quadmpc::app::fnv1a64;
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(quadmpc::app::hex64(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
}

TEST(SweepPlan, ProductOrderFirstAxisSlowestSeedsInnermost) {
  quadmpc::app::SweepRequest req;
  req.sets = {"duration=1", "controller.stage1.horizon=5,10", "goal.position=[10,0,1],[9,0,1.5]"};
  req.seeds = quadmpc::app::SeedRange{3, 4};
  const auto plan = quadmpc::app::plan_sweep(req);
  ASSERT_EQ(plan.runs.size(), 8u);
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_EQ(plan.fixed, std::vector<std::string>{"duration=1"});
  const std::vector<std::vector<std::string>> values{{"5", "[10,0,1]"}, {"5", "[10,0,1]"}, {"5", "[9,0,1.5]"},
                                                     {"5", "[9,0,1.5]"}, {"10", "[10,0,1]"}, {"10", "[10,0,1]"},
                                                     {"10", "[9,0,1.5]"}, {"10", "[9,0,1.5]"}};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(plan.runs[i].index, i);
    EXPECT_EQ(plan.runs[i].axis_values, values[i]) << i;
    EXPECT_EQ(plan.runs[i].seed, 3u + i % 2) << i;
    EXPECT_EQ(plan.runs[i].id.size(), 16u);
    EXPECT_EQ(plan.runs[i].id, quadmpc::app::hex64(quadmpc::app::fnv1a64(plan.runs[i].resolved_yaml)));
    // A thread worker flies the planned scenario: the one the resolved YAML loads back to.
    ASSERT_TRUE(plan.runs[i].runs_in_threads && plan.runs[i].scenario) << i;
    EXPECT_TRUE(*plan.runs[i].scenario ==
                quadmpc::load_scenario_string(plan.runs[i].resolved_yaml, "scenario.resolved.yaml", {}))
        << i;
  }
  // The same request plans the same ids, at any number of planning threads; shards partition
  // the indices.
  EXPECT_EQ(quadmpc::app::plan_sweep(req).runs[5].id, plan.runs[5].id);
  req.threads = 3;
  const auto threaded = quadmpc::app::plan_sweep(req);
  ASSERT_EQ(threaded.runs.size(), plan.runs.size());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(threaded.runs[i].resolved_yaml, plan.runs[i].resolved_yaml);
    EXPECT_EQ(threaded.runs[i].overrides, plan.runs[i].overrides);
  }
  EXPECT_EQ(threaded.description(), plan.description());
  req.threads = 1;
  req.shard = {2, 3};
  const auto shard = quadmpc::app::plan_sweep(req);
  EXPECT_TRUE(shard.in_shard(1) && shard.in_shard(4) && shard.in_shard(7));
  EXPECT_FALSE(shard.in_shard(0) || shard.in_shard(2) || shard.in_shard(3));
}

TEST(SweepPlan, BadRequestsAreInputErrors) {
  using quadmpc::app::plan_sweep;
  quadmpc::app::SweepRequest req;
  req.sets = {"seed=1,2"};
  EXPECT_THROW(plan_sweep(req), quadmpc::InputError);
  req.sets = {"controller.stage1.horizon=5,5"};  // two runs, one scenario
  EXPECT_THROW(plan_sweep(req), quadmpc::InputError);
  req.sets = {"controller.stage1.horizon=5,,10"};
  EXPECT_THROW(plan_sweep(req), quadmpc::InputError);
  req.sets = {"vehicle.mass=-1"};  // the base scenario itself is invalid
  EXPECT_THROW(plan_sweep(req), quadmpc::InputError);
  EXPECT_THROW(quadmpc::app::parse_shard("3/2"), quadmpc::InputError);
  EXPECT_THROW(quadmpc::app::parse_shard("0/2"), quadmpc::InputError);
  EXPECT_THROW(quadmpc::app::parse_seed_range("5..2"), quadmpc::InputError);
  EXPECT_EQ(quadmpc::app::parse_seed_range("7").last, 7u);
}

TEST(Sweep, SameTableInTheSameOrderAtOneAndTwoJobs) {
  const fs::path one = fresh_dir("jobs1"), two = fresh_dir("jobs2");
  const Result a = cli("sweep " + kSweep + " --jobs 1 --out " + one.string());
  ASSERT_EQ(a.status, 0) << a.err;
  const Result b = cli("sweep " + kSweep + " --jobs 2 --out " + two.string());
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(without_wall_clock(one / "sweep.csv"), without_wall_clock(two / "sweep.csv"));
  EXPECT_NE(a.out.find("sweep.csv"), std::string::npos);
  EXPECT_EQ(a.err, "");

  const auto t = rows(one / "sweep.csv");
  ASSERT_EQ(t.size(), 5u);
  const std::vector<std::string> expected_head{"run_id", "index", "controller.stage1.horizon", "seed", "status", "error",
      "reached_goal", "time_to_goal", "steps_to_goal", "final_position_error", "steady_state_error", "min_clearance",
      "collisions", "max_tilt", "max_yaw", "solver_failures", "fallbacks", "solve_time_mean_ms", "solve_time_p50_ms",
      "solve_time_p95_ms", "solve_time_max_ms", "wall_time_s", "steps", "stage2_start_time",
      "disturbance_estimate_error", "state_estimate_rmse", "hover_position_error_rms", "wind_estimate_error_rms",
      "tracking_cost"};
  EXPECT_EQ(t[0], expected_head);
  const std::vector<std::pair<std::string, std::string>> order{{"5", "1"}, {"5", "2"}, {"10", "1"}, {"10", "2"}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(t[i + 1][1], std::to_string(i));
    EXPECT_EQ(t[i + 1][2], order[i].first);
    EXPECT_EQ(t[i + 1][3], order[i].second);
    EXPECT_EQ(t[i + 1][4], "ok");
    EXPECT_EQ(t[i + 1][column(t[0], "steps")], "10");
    // The run folder holds the three files, and its resolved scenario hashes to its id.
    const fs::path run = one / "runs" / t[i + 1][0];
    for (const char* f : {"log.csv", "summary.json", "scenario.resolved.yaml"}) EXPECT_TRUE(fs::exists(run / f)) << f;
    EXPECT_EQ(quadmpc::app::hex64(quadmpc::app::fnv1a64(slurp(run / "scenario.resolved.yaml"))), t[i + 1][0]);
  }
  // Run again: nothing to do, the same table.
  const Result again = cli("sweep " + kSweep + " --jobs 2 --out " + one.string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("0 run now, 4 found from before"), std::string::npos) << again.out;
  EXPECT_EQ(without_wall_clock(one / "sweep.csv"), without_wall_clock(two / "sweep.csv"));
}

TEST(Sweep, LogsNoneKeepsTheSummariesAndGivesTheSameTable) {
  const fs::path full = fresh_dir("logs_full"), none = fresh_dir("logs_none");
  const Result a = cli("sweep " + kSweep + " --jobs 2 --out " + full.string());
  ASSERT_EQ(a.status, 0) << a.err;
  const Result b = cli("sweep " + kSweep + " --jobs 2 --logs none --out " + none.string());
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(without_wall_clock(full / "sweep.csv"), without_wall_clock(none / "sweep.csv"));
  const auto t = rows(none / "sweep.csv");
  ASSERT_EQ(t.size(), 5u);
  for (int i = 1; i <= 4; ++i) {
    const fs::path run = none / "runs" / t[i][0];
    EXPECT_TRUE(fs::exists(run / "summary.json"));
    EXPECT_TRUE(fs::exists(run / "scenario.resolved.yaml"));
    EXPECT_FALSE(fs::exists(run / "log.csv"));
    // The summary is the same flight's: equal to the full sweep's, wall clock aside.
    auto sa = nlohmann::json::parse(slurp(full / "runs" / t[i][0] / "summary.json"));
    auto sb = nlohmann::json::parse(slurp(run / "summary.json"));
    for (auto* j : {&sa, &sb}) {
      j->erase("wall_time_s");
      j->erase("solve_time_ms");
    }
    EXPECT_EQ(sa, sb) << t[i][0];
  }
  // `run --logs none` writes the same two files; a bad value is one located line, exit 2.
  const fs::path one = fresh_dir("run_logs_none");
  const Result r = cli("run --set duration=1 --logs none --quiet --out " + one.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(one / "summary.json"));
  EXPECT_FALSE(fs::exists(one / "log.csv"));
  for (const std::string& bad : {"run --logs some --out " + (one / "x").string(), "sweep " + kSweep + " --logs some"}) {
    const Result e = cli(bad);
    EXPECT_EQ(e.status, 2) << bad;
    EXPECT_EQ(e.err, "--logs:0:0: expected full or none, got 'some'\n") << bad;
    EXPECT_FALSE(fs::exists(one / "x")) << bad;
  }
}

TEST(Sweep, KilledAtARandomMomentAndResumedGivesTheSameTable) {
  // 3 x 2 = 6 runs at one job, killed after the first one or two finished. Ipopt keeps each run
  // long enough (about 0.3 s for 3 s of flight) to be caught in the middle of the next one; with
  // the default riccati backend the whole sweep can end within the random delay.
  const std::string args = "sweep --set duration=3 --set controller.solver=ipopt "
                           "--set controller.stage1.horizon=5,10,15 --seeds 1..2 --jobs 1 --out ";
  const fs::path whole = fresh_dir("uninterrupted"), cut = fresh_dir("killed");
  ASSERT_EQ(cli(args + whole.string()).status, 0);

  const std::string command = std::string(QUADMPC_BINARY) + " " + args + cut.string() + " >/dev/null 2>&1";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setpgid(0, 0);  // its own process group, so the kill takes the children too
    ::execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  std::mt19937_64 rng(std::random_device{}());
  const int want = 1 + static_cast<int>(rng() % 2);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (static_cast<int>(finished_runs(cut).size()) < want && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 150));  // anywhere inside the next run
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";

  const auto before = finished_runs(cut);
  ASSERT_GE(static_cast<int>(before.size()), want);
  ASSERT_LT(before.size(), 6u) << "the sweep finished before it could be killed";
  EXPECT_FALSE(fs::exists(cut / "sweep.csv"));
  std::map<std::string, std::pair<ino_t, std::int64_t>> stamp;  // summary.json inode and mtime
  for (const auto& id : before) {
    struct stat st{};
    ASSERT_EQ(::stat((cut / "runs" / id / "summary.json").c_str(), &st), 0) << "finished run without summary " << id;
    stamp[id] = {st.st_ino, static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
  }

  const Result resumed = cli(args + cut.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(6 - before.size()) + " run now, " + std::to_string(before.size()) +
                             " found from before"), std::string::npos) << resumed.out;
  EXPECT_FALSE(has_tmp(cut));
  EXPECT_EQ(without_wall_clock(cut / "sweep.csv"), without_wall_clock(whole / "sweep.csv"));
  for (const auto& [id, s] : stamp) {  // nothing already done was redone
    struct stat st{};
    ASSERT_EQ(::stat((cut / "runs" / id / "summary.json").c_str(), &st), 0);
    EXPECT_EQ(st.st_ino, s.first) << id;
    EXPECT_EQ(static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec, s.second) << id;
  }
  // Every finished run's log equals the uninterrupted sweep's.
  for (const auto& id : finished_runs(whole))
    EXPECT_EQ(cli("compare " + (cut / "runs" / id).string() + " " + (whole / "runs" / id).string()).status, 0) << id;
}

TEST(Sweep, AFolderEmptiedByAPowerLossIsFlownAgainOnResume) {
  // Thread workers write without a flush per file (one syncfs when the sweep ends): a power loss
  // before it can leave a renamed folder whose files are empty. On resume such a folder is not
  // taken as finished: it is removed and flown again, and the table equals the first one.
  const fs::path dir = fresh_dir("power_loss");
  const Result a = cli("sweep " + kSweep + " --jobs 2 --logs none --out " + dir.string());
  ASSERT_EQ(a.status, 0) << a.err;
  const std::string table = without_wall_clock(dir / "sweep.csv");
  const auto t = rows(dir / "sweep.csv");
  ASSERT_EQ(t.size(), 5u);
  for (const char* name : {"summary.json", "scenario.resolved.yaml"}) {
    const fs::path run = dir / "runs" / t[2][0];
    { std::ofstream truncate(run / name, std::ios::trunc); }
    ASSERT_EQ(fs::file_size(run / name), 0u);
    const Result b = cli("sweep " + kSweep + " --jobs 2 --logs none --out " + dir.string());
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_NE(b.out.find("1 run now, 3 found from before"), std::string::npos) << name << ": " << b.out;
    EXPECT_GT(fs::file_size(run / name), 0u) << name;
    EXPECT_EQ(without_wall_clock(dir / "sweep.csv"), table) << name;
  }
}

TEST(Sweep, ShardsMergedEqualTheUnshardedSweep) {
  const fs::path whole = fresh_dir("unsharded"), base = fresh_dir("shards");
  ASSERT_EQ(cli("sweep " + kSweep + " --jobs 2 --out " + whole.string()).status, 0);
  std::string dirs;
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = base / ("shard-" + std::to_string(k));
    const Result r = cli("sweep " + kSweep + " --shard " + std::to_string(k) + "/3 --out " + d.string());
    ASSERT_EQ(r.status, 0) << r.err;
    dirs += " " + d.string();
    EXPECT_EQ(rows(d / "sweep.csv").size(), k == 1 ? 3u : 2u);  // indices {0, 3}, {1}, {2}
  }
  const Result m = cli("merge" + dirs + " --out " + (base / "merged").string());
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(without_wall_clock(base / "merged" / "sweep.csv"), without_wall_clock(whole / "sweep.csv"));

  // Missing, doubled and foreign shards are refused with one line.
  const std::string s1 = (base / "shard-1").string(), s2 = (base / "shard-2").string(), s3 = (base / "shard-3").string();
  for (const std::string& bad : {s1 + " " + s2, s1 + " " + s1 + " " + s3, s1 + " " + s2 + " " + whole.string()}) {
    const Result r = cli("merge " + bad + " --out " + (base / "bad").string());
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const fs::path other = base / "other-sweep";
  ASSERT_EQ(cli("sweep --set duration=1 --set controller.stage1.horizon=5,15 --seeds 1..2 --shard 3/3 --out " +
                    other.string()).status, 0);
  const Result foreign = cli("merge " + s1 + " " + s2 + " " + other.string() + " --out " + (base / "bad").string());
  EXPECT_EQ(foreign.status, 2);
  EXPECT_NE(foreign.err.find("not a shard of the same sweep"), std::string::npos) << foreign.err;
}

TEST(Sweep, AFailingRunGetsAnErrorRowAndTheOthersFinish) {
  // horizon 0 is rejected by the loader (in the parent); terminal_level 1e6 passes the loader
  // but the child's design rejects it (exit 2); the remaining run succeeds.
  const fs::path dir = fresh_dir("failing");
  const std::string args = "sweep --set duration=1 --set controller.stage1.horizon=5,0 "
                           "--set controller.stage2.terminal_level=0.01,1e6 --jobs 2 --out " + dir.string();
  const Result r = cli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = rows(dir / "sweep.csv");
  ASSERT_EQ(t.size(), 5u);
  const int status = column(t[0], "status"), error = column(t[0], "error"), steps = column(t[0], "steps");
  EXPECT_EQ(t[1][status], "ok");
  EXPECT_EQ(t[1][steps], "10");
  EXPECT_EQ(t[2][status], "error");
  EXPECT_NE(t[2][error].find("terminal_level"), std::string::npos) << t[2][error];
  EXPECT_EQ(t[2][steps], "");
  for (int i : {3, 4}) {
    EXPECT_EQ(t[i][status], "error");
    EXPECT_NE(t[i][error].find("--set:2:29: controller.stage1.horizon: empty horizon"), std::string::npos) << t[i][error];
  }
  EXPECT_TRUE(fs::exists(dir / "runs" / (t[2][0] + ".error")));
  EXPECT_FALSE(has_tmp(dir));

  // A resume does not redo failed runs; --retry-failed does.
  const Result again = cli(args);
  EXPECT_NE(again.out.find("0 run now, 4 found from before"), std::string::npos) << again.out;
  const Result retry = cli(args + " --retry-failed");
  EXPECT_NE(retry.out.find("1 run now, 1 found from before"), std::string::npos) << retry.out;
  const auto retried = rows(dir / "sweep.csv");
  ASSERT_EQ(retried.size(), 5u);
  EXPECT_EQ(retried[2][status], "error");
  EXPECT_EQ(retried[2][error], t[2][error]);
}

namespace {

/// Every file of a sweep folder that a run wrote, by path under DIR, wall-clock figures blanked.
std::map<std::string, std::string> sweep_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel == ".lock" || rel == "sweep.json") continue;
    std::string text = slurp(e.path());
    if (e.path().filename() == "summary.json") {
      auto j = nlohmann::json::parse(text);
      j.erase("wall_time_s");
      j.erase("solve_time_ms");
      text = j.dump(1);
    } else if (e.path().filename() == "log.csv" || e.path().filename() == "sweep.csv") {
      text = without_wall_clock(e.path());
    }
    files[rel] = text;
  }
  return files;
}

quadmpc::app::SweepPlan plan_of(const std::vector<std::string>& sets, std::optional<quadmpc::app::SeedRange> seeds = {}) {
  quadmpc::app::SweepRequest req;
  req.sets = sets;
  req.seeds = seeds;
  return quadmpc::app::plan_sweep(req);
}

}  // namespace

TEST(Sweep, ThreadAndProcessWorkersWriteTheSameFiles) {
  // riccati runs fly in threads, ipopt runs in child processes; one run fails in its design
  // (terminal level above c_max: an error row whose text comes from the worker).
  const auto plan = plan_of({"duration=1", "controller.solver=riccati,ipopt", "controller.stage2.terminal_level=0.01,1e6"},
                            quadmpc::app::SeedRange{1, 2});
  ASSERT_EQ(plan.runs.size(), 8u);
  std::map<std::string, std::string> reference;
  for (const auto workers : {quadmpc::app::SweepWorkers::kProcesses, quadmpc::app::SweepWorkers::kThreads}) {
    for (const int jobs : {1, 2}) {
      quadmpc::app::SweepOptions o;
      o.out = fresh_dir("workers_" + std::to_string(static_cast<int>(workers)) + "_" + std::to_string(jobs));
      o.jobs = jobs;
      o.workers = workers;
      o.executable = QUADMPC_BINARY;
      const auto r = quadmpc::app::run_sweep(plan, o);
      EXPECT_EQ(r.executed, 8);
      const bool threads = workers == quadmpc::app::SweepWorkers::kThreads;
      EXPECT_EQ(r.in_threads, threads ? 4 : 0);             // the riccati runs
      EXPECT_EQ(r.designs_computed, threads ? 2u : 0u);     // one per terminal level, shared by the seeds
      int ok = 0;
      for (const auto& row : r.rows) ok += row.ok;
      EXPECT_EQ(ok, 4);
      EXPECT_FALSE(has_tmp(o.out));
      const auto files = sweep_files(o.out);
      // 4 run folders (log.csv, summary.json, scenario.resolved.yaml, halfplanes.csv), 4 .error
      // files, sweep.csv
      EXPECT_EQ(files.size(), 4u * 4u + 4u + 1u);
      if (reference.empty()) reference = files;
      else EXPECT_EQ(files, reference) << "workers " << static_cast<int>(workers) << ", jobs " << jobs;
    }
  }
  // The error row of a design failure names the key in the run's resolved scenario.
  const std::string csv = reference["sweep.csv"];
  EXPECT_NE(csv.find("scenario.resolved.yaml:"), std::string::npos) << csv;
  EXPECT_NE(csv.find("controller.stage2.terminal_level: terminal level above the largest safe level"), std::string::npos) << csv;
}

TEST(Sweep, StoppedBySignalKeepsWhatFinishedAndResumes) {
  const auto plan = plan_of({"duration=3", "controller.stage1.horizon=8,10"}, quadmpc::app::SeedRange{1, 4});
  for (const auto workers : {quadmpc::app::SweepWorkers::kThreads, quadmpc::app::SweepWorkers::kProcesses}) {
    const std::string tag = std::to_string(static_cast<int>(workers));
    quadmpc::app::SweepOptions o;
    o.out = fresh_dir("stopped_" + tag);
    o.jobs = 2;
    o.workers = workers;
    o.executable = QUADMPC_BINARY;
    volatile std::sig_atomic_t stop = 0;
    o.stop = &stop;
    // As the CLI's handler would: SIGTERM once two runs finished, while others are in flight.
    const auto r = quadmpc::app::run_sweep(plan, o, [&](const quadmpc::app::SweepProgress& p) {
      if (p.done >= 2) stop = SIGTERM;
    });
    EXPECT_EQ(r.stopped_by, SIGTERM);
    EXPECT_FALSE(has_tmp(o.out));
    const auto kept = finished_runs(o.out);
    EXPECT_GE(kept.size(), 2u);
    EXPECT_LT(kept.size(), 8u) << "the stop came too late to test anything";
    int ok = 0;
    for (const auto& row : r.rows) {
      ok += row.ok;
      EXPECT_EQ(row.recorded, row.ok) << row.error;  // no run fails here: what is on disk finished
      if (!row.ok) {
        EXPECT_TRUE(row.error == "not run" || row.error.starts_with("interrupted by signal 15")) << row.error;
      }
    }
    EXPECT_EQ(ok, static_cast<int>(kept.size()));
    // Resumed: the table of a sweep that was never stopped.
    stop = 0;
    const auto resumed = quadmpc::app::run_sweep(plan, o);
    EXPECT_EQ(resumed.stopped_by, 0);
    EXPECT_EQ(resumed.executed, 8 - static_cast<int>(kept.size()));
    quadmpc::app::SweepOptions whole = o;
    whole.out = fresh_dir("unstopped_" + tag);
    whole.stop = nullptr;
    quadmpc::app::run_sweep(plan, whole);
    EXPECT_EQ(without_wall_clock(o.out / "sweep.csv"), without_wall_clock(whole.out / "sweep.csv"));
  }
}

TEST(Sweep, SigintAndSigtermStopTheCommandWithTheirExitStatus) {
  for (const auto& [sig, status] : std::vector<std::pair<int, int>>{{SIGINT, 130}, {SIGTERM, 143}}) {
    const fs::path dir = fresh_dir("signal_" + std::to_string(sig));
    fs::create_directories(work_dir());
    const std::string err_path = (work_dir() / ("signal_" + std::to_string(sig) + ".err")).string();
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int out = ::open("/dev/null", O_WRONLY), errfd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out < 0 || errfd < 0 || ::dup2(out, 1) < 0 || ::dup2(errfd, 2) < 0) ::_exit(126);
      ::execl(QUADMPC_BINARY, QUADMPC_BINARY, "sweep", source_path("scenarios/random_forest.yaml").c_str(), "--seeds",
              "1..400", "--jobs", "2", "--logs", "none", "--quiet", "--out", dir.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Signal it once it is flying (a run finished), not while it is still planning.
    int raw = 0;
    for (int i = 0; i < 6000 && finished_runs(dir).empty() && ::waitpid(pid, &raw, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (finished_runs(dir).empty()) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      FAIL() << "no run finished in 60 s, or the sweep ended: " << slurp(err_path);
    }
    ::kill(pid, sig);
    ASSERT_EQ(::waitpid(pid, &raw, 0), pid);
    ASSERT_TRUE(WIFEXITED(raw)) << "killed by the signal instead of stopping";
    EXPECT_EQ(WEXITSTATUS(raw), status);
    const std::string err = slurp(err_path);
    EXPECT_NE(err.find(sig == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM"), std::string::npos) << "signal " << sig << ": " << err;
    EXPECT_NE(err.find("run the same command again to resume"), std::string::npos) << err;
    EXPECT_FALSE(has_tmp(dir));
    EXPECT_LT(finished_runs(dir).size(), 400u);
    EXPECT_TRUE(fs::exists(dir / "sweep.csv"));
  }
}

TEST(Sweep, ResumingWithADifferentCommandIsRefused) {
  const fs::path dir = fresh_dir("different");
  ASSERT_EQ(cli("sweep --set duration=1 --set controller.stage1.horizon=5,10 --out " + dir.string()).status, 0);
  for (const std::string other : {"--set duration=1 --set controller.stage1.horizon=5,15",
                                   "--set duration=1 --set controller.stage1.horizon=5,10 --seeds 1..2",
                                   "--set duration=1 --set controller.stage1.horizon=5,10 --shard 1/2"}) {
    const Result r = cli("sweep " + other + " --out " + dir.string());
    EXPECT_EQ(r.status, 2) << other;
    EXPECT_NE(r.err.find("holds a different sweep"), std::string::npos) << r.err;
  }
}

TEST(Sweep, AxisOverListValues) {
  const fs::path dir = fresh_dir("lists");
  const Result r = cli("sweep --set duration=1 --set 'goal.position=[10,0,1],[9,0,1.5]' --set 'name=\"x, y\"' --out " +
                           dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(dir / "sweep.csv");
  EXPECT_NE(csv.find(",0,\"[10,0,1]\",1,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1,\"[9,0,1.5]\",1,ok,"), std::string::npos) << csv;
}

namespace {
/// Removes this process's scratch folder when every test passed (kept for a look otherwise).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) fs::remove_all(work_dir());
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);
}  // namespace
