// quadmpc report: the figures per variant recomputed from sweep.csv, the page and its PNGs, and
// bad folders as one located line with exit status 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>

#include "batch/batch_test_util.hpp"
#include "quadmpc/app/report.hpp"
#include "quadmpc/common/error.hpp"

using namespace batch_test;

namespace {

bool is_png(const fs::path& p) { return slurp(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null") == 0; }

/// A small sweep with two variants of 3 seeds and one failing variant (terminal level above c_max).
fs::path small_sweep() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("report_sweep");
    const Result r = cli("sweep " + source_path("scenarios/random_forest.yaml") +
                         " --set duration=8 --set controller.stage1.horizon=5,10 "
                         "--set controller.stage2.terminal_level=0.01,1e6 --seeds 1..3 --logs none --quiet --out " +
                         d.string());
    EXPECT_EQ(r.status, 0) << r.err;
    return d;
  }();
  return dir;
}

}  // namespace

TEST(Report, FiguresPerVariantAreThoseOfTheSweepTable) {
  const fs::path dir = small_sweep();
  const auto report = quadmpc::app::sweep_report(dir);
  const auto t = rows(dir / "sweep.csv");
  ASSERT_EQ(t.size(), 13u);  // 2 x 2 variants x 3 seeds
  const auto& h = t[0];
  const int horizon = column(h, "controller.stage1.horizon"), level = column(h, "controller.stage2.terminal_level");
  ASSERT_EQ(report["variants"].size(), 4u);
  ASSERT_EQ(report["runs"], 12);
  for (const auto& v : report["variants"]) {
    // The same figures, counted here from the rows of this variant.
    int runs = 0, ok = 0, reached = 0, collisions = 0, failures = 0;
    std::vector<double> clearance, ttg, cost;
    for (std::size_t i = 1; i < t.size(); ++i) {
      const auto& r = t[i];
      if (r[horizon] != v["values"]["controller.stage1.horizon"] || r[level] != v["values"]["controller.stage2.terminal_level"])
        continue;
      ++runs;
      if (r[column(h, "status")] != "ok") continue;
      ++ok;
      reached += r[column(h, "reached_goal")] == "true";
      collisions += std::stoi(r[column(h, "collisions")]);
      failures += std::stoi(r[column(h, "solver_failures")]);
      clearance.push_back(std::stod(r[column(h, "min_clearance")]));
      cost.push_back(std::stod(r[column(h, "tracking_cost")]));
      if (r[column(h, "reached_goal")] == "true") ttg.push_back(std::stod(r[column(h, "time_to_goal")]));
    }
    EXPECT_EQ(v["runs"], runs);
    EXPECT_EQ(v["ok"], ok);
    EXPECT_EQ(v["errors"], runs - ok);
    EXPECT_EQ(v["reached_goal"], reached);
    EXPECT_EQ(v["collisions"], collisions);
    EXPECT_EQ(v["solver_failures"], failures);
    EXPECT_DOUBLE_EQ(v["goal_rate"].get<double>(), static_cast<double>(reached) / runs);
    if (clearance.empty()) {
      EXPECT_TRUE(v["min_clearance_m"]["min"].is_null());
    } else {
      EXPECT_DOUBLE_EQ(v["min_clearance_m"]["min"].get<double>(), *std::min_element(clearance.begin(), clearance.end()));
      EXPECT_DOUBLE_EQ(v["min_clearance_m"]["max"].get<double>(), *std::max_element(clearance.begin(), clearance.end()));
      std::sort(clearance.begin(), clearance.end());
      EXPECT_DOUBLE_EQ(v["min_clearance_m"]["median"].get<double>(), clearance[1]);  // 3 runs
      EXPECT_EQ(v["samples"]["time_to_goal_s"].size(), ttg.size());
    }
    if (cost.empty()) {
      EXPECT_TRUE(v["tracking_cost_m2s"]["median"].is_null());
    } else {
      std::sort(cost.begin(), cost.end());
      EXPECT_DOUBLE_EQ(v["tracking_cost_m2s"]["median"].get<double>(), cost[1]);  // 3 runs
      EXPECT_DOUBLE_EQ(v["tracking_cost_m2s"]["max"].get<double>(), cost[2]);
      EXPECT_GT(cost[0], 0.0);
    }
  }
  // The failing variant: 3 errors, listed with their run ids; the others fly.
  const auto& failing = report["variants"][1];
  EXPECT_EQ(failing["label"], "controller.stage1.horizon=5, controller.stage2.terminal_level=1e6");
  EXPECT_EQ(failing["errors"], 3);
  ASSERT_EQ(failing["notable"].size(), 3u);
  EXPECT_EQ(failing["notable_runs"], 3);
  EXPECT_NE(failing["notable"][0].get<std::string>().find("terminal level above the largest safe level"), std::string::npos);
  EXPECT_EQ(report["variants"][0]["errors"], 0);
  EXPECT_EQ(report["all"]["runs"], 12);
  EXPECT_EQ(report["all"]["errors"], 6);
  // Numeric keys are told apart (they get a goal-rate figure).
  EXPECT_TRUE(report["axes"][0]["numeric"].get<bool>());
}

TEST(Report, ThePageEmbedsItsFiguresAndTable) {
  const fs::path dir = small_sweep(), out = fresh_dir("report_out");
  const Result r = cli("report " + dir.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("| controller.stage1.horizon=10, controller.stage2.terminal_level=0.01 | 3 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **all runs** | 12 | 6 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Runs that failed, collided or missed the goal"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "report.json"));
  if (!have_matplotlib()) GTEST_SKIP() << "no matplotlib for /usr/bin/python3: the figures are not drawn";
  EXPECT_EQ(r.err, "");
  for (const char* f : {"min_clearance.png", "time_to_goal.png", "goal_rate_controller_stage1_horizon.png",
                        "goal_rate_controller_stage2_terminal_level.png"}) {
    EXPECT_TRUE(is_png(out / f)) << f;
    EXPECT_NE(md.find(std::string("](") + f + ")"), std::string::npos) << f;
  }
  EXPECT_NE(r.out.find("report of 12 runs in 4 variants"), std::string::npos) << r.out;
}

TEST(Report, NoFiguresWhenAskedAndWhenTheScriptFails) {
  const fs::path dir = small_sweep(), out = fresh_dir("report_nofig");
  const Result r = cli("report " + dir.string() + " --no-figures --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "min_clearance.png"));
  EXPECT_NE(slurp(out / "report.md").find("Not drawn: --no-figures."), std::string::npos);
  // A figure script that fails: the page says why, the command warns on stderr.
  const fs::path broken = fresh_dir("broken_scripts");
  fs::create_directories(broken);
  { std::ofstream(broken / "report_figures") << "import sys\nsys.stderr.write('report_figures: broken on purpose\\n')\nsys.exit(2)\n"; }
  const Result w = shell("QUADMPC_SCRIPTS=" + broken.string() + " " + QUADMPC_BINARY + " report " + dir.string() +
                         " --out " + out.string());
  ASSERT_EQ(w.status, 0) << w.err;
  EXPECT_NE(w.err.find("quadmpc report: warning: no figures:"), std::string::npos) << w.err;
  EXPECT_NE(w.err.find("broken on purpose"), std::string::npos) << w.err;
  EXPECT_NE(slurp(out / "report.md").find("broken on purpose"), std::string::npos);
}

TEST(Report, NotASweepFolderIsOneLineAndExitTwo) {
  const fs::path empty = fresh_dir("report_empty");
  fs::create_directories(empty);
  const Result a = cli("report " + empty.string());
  EXPECT_EQ(a.status, 2);
  EXPECT_NE(a.err.find("not a finished sweep folder (expected sweep.json and sweep.csv"), std::string::npos) << a.err;
  EXPECT_EQ(std::count(a.err.begin(), a.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(empty / "report"));
  // A damaged table: the line of the bad row.
  const fs::path bad = fresh_dir("report_bad");
  fs::create_directories(bad);
  fs::copy_file(small_sweep() / "sweep.json", bad / "sweep.json");
  std::string csv = slurp(small_sweep() / "sweep.csv");
  csv += "only,three,cells\n";
  { std::ofstream(bad / "sweep.csv") << csv; }
  const Result b = cli("report " + bad.string());
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("sweep.csv:14:1: expected "), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(bad / "report"));
}
