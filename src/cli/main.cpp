// quadmpc: command line. The only place that prints. Exit status: 0 done, 2 bad input or
// usage, 1 internal failure.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include "quadmpc/app/bench.hpp"
#include "quadmpc/app/profile.hpp"
#include "quadmpc/app/report.hpp"
#include "quadmpc/app/commands.hpp"
#include "quadmpc/app/compare.hpp"
#include "quadmpc/app/sweep.hpp"
#include "quadmpc/common/error.hpp"
#include "quadmpc/io/files.hpp"
#include "quadmpc/scenario/schema.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/controller_design.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitInput = 2;

struct CommonOptions {
  std::string scenario;
  std::vector<std::string> sets;
};

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("SCENARIO", o.scenario,
                  "scenario YAML file (default: the embedded paper forest, scenarios/paper.yaml)");
  cmd->add_option("--set", o.sets,
                  "override a scenario key, key.path=value (YAML value; repeatable), "
                  "e.g. --set controller.stage1.horizon=15 --set goal.position=[8,1,1]")
      ->allow_extra_args(false)
      ->take_last();
  // take_last would keep only one: collect all occurrences instead.
  cmd->get_option("--set")->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

int run_analyze(const CommonOptions& o, bool json) {
  const auto loaded = quadmpc::app::load(o.scenario, o.sets);
  quadmpc::sim::visit_model(loaded.scenario.controller.model, [&](auto nx) {
    const auto design = quadmpc::sim::design_controller<nx()>(loaded.scenario, loaded.locations);
    if (json) std::cout << quadmpc::app::analysis_json(loaded.scenario, design).dump(2) << "\n";
    else std::cout << quadmpc::app::analysis_text(loaded.scenario, design);
  });
  return kExitOk;
}

/// --logs full|none, or bad input located at --logs.
quadmpc::app::LogFiles log_files(const std::string& text) {
  if (const auto l = quadmpc::app::parse_log_files(text)) return *l;
  throw quadmpc::InputError("--logs", 0, 0, "", "expected full or none, got '" + text + "'");
}

int run_run(const CommonOptions& o, const std::string& out, bool quiet, const std::string& logs_text) {
  const quadmpc::app::LogFiles logs = log_files(logs_text);
  const auto loaded = quadmpc::app::load(o.scenario, o.sets);
  quadmpc::sim::visit_model(loaded.scenario.controller.model, [&](auto nx) {
    const auto design = quadmpc::sim::design_controller<nx()>(loaded.scenario, loaded.locations);
    const std::filesystem::path dir = out.empty() ? quadmpc::app::fresh_output_dir(loaded.scenario.name) : std::filesystem::path(out);
    quadmpc::app::prepare_output_dir(dir);  // before the flight, so a bad --out costs nothing
    const auto result = quadmpc::sim::run_closed_loop(loaded.scenario, design);
    const std::vector<std::string> files = quadmpc::app::write_run(dir, loaded.scenario, result, logs);
    if (!quiet) std::cout << quadmpc::app::summary_text(result.summary, dir, files, logs);
  });
  return kExitOk;
}

int available_cores() {
  cpu_set_t set;
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

std::string number_text(const nlohmann::json& v, int precision = 4) {
  if (v.is_null()) return "-";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) {
    std::ostringstream o;
    o.precision(precision);
    o << v.get<double>();
    return o.str();
  }
  return v.dump();
}

/// The compact per-run table printed at the end of a sweep.
std::string sweep_table(const quadmpc::app::SweepPlan& plan, const quadmpc::app::SweepResult& r) {
  std::vector<std::string> head{"index", "run_id"};
  for (const auto& a : plan.axes) head.push_back(a.key);
  for (const char* c : {"seed", "status", "reached", "t_goal_s", "steps_to_goal", "solver_failures", "fallbacks", "wall_s"})
    head.push_back(c);
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : r.rows) {
    std::vector<std::string> cells{std::to_string(row.index), row.id};
    for (const auto& v : row.axis_values) cells.push_back(v);
    cells.push_back(std::to_string(row.seed));
    cells.push_back(row.ok ? "ok" : "error");
    if (row.ok) {
      for (const char* k : {"reached_goal", "time_to_goal", "steps_to_goal", "solver_failures", "fallbacks", "wall_time_s"})
        cells.push_back(number_text(row.summary.value(k, nlohmann::json(nullptr))));
    } else {
      cells.push_back(row.error);
    }
    rows.push_back(std::move(cells));
  }
  std::vector<std::size_t> width(head.size());
  for (std::size_t j = 0; j < head.size(); ++j) width[j] = head[j].size();
  for (const auto& cells : rows) {
    const std::size_t aligned = cells.size() == head.size() ? cells.size() : cells.size() - 1;  // an error spans
    for (std::size_t j = 0; j < aligned; ++j) width[j] = std::max(width[j], cells[j].size());
  }
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& cells) {
    std::string l;
    for (std::size_t j = 0; j < cells.size(); ++j) {
      l += cells[j];
      if (j + 1 < cells.size()) l += std::string(width[j] - std::min(width[j], cells[j].size()) + 2, ' ');
    }
    o << l << "\n";
  };
  line(head);
  for (const auto& cells : rows) line(cells);
  return o.str();
}

struct SweepCliOptions {
  CommonOptions common;
  std::string seeds, shard, out, logs = "full", workers = "threads";
  int jobs = 0;
  bool quiet = false, retry_failed = false;
};

/// The signal that asked a sweep to stop (SIGINT, SIGTERM), 0 until then.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

/// SIGINT and SIGTERM set g_stop_signal for the life of this object, then the old handlers return.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    ::sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

int run_sweep(const SweepCliOptions& o) {
  quadmpc::app::SweepRequest request;
  request.scenario_path = o.common.scenario;
  request.sets = o.common.sets;
  if (!o.seeds.empty()) request.seeds = quadmpc::app::parse_seed_range(o.seeds);
  if (!o.shard.empty()) request.shard = quadmpc::app::parse_shard(o.shard);
  const int jobs = o.jobs > 0 ? o.jobs : available_cores();
  request.threads = jobs;
  const auto plan = quadmpc::app::plan_sweep(request);
  quadmpc::app::SweepOptions options;
  options.out = o.out.empty() ? plan.default_out() : std::filesystem::path(o.out);
  options.jobs = jobs;
  options.retry_failed = o.retry_failed;
  options.logs = log_files(o.logs);
  if (const auto w = quadmpc::app::parse_sweep_workers(o.workers)) options.workers = *w;
  else throw quadmpc::InputError("--workers", 0, 0, "", "expected threads or processes, got '" + o.workers + "'");
  const StopSignals stop_signals;
  options.stop = &g_stop_signal;
  const bool progress_line = !o.quiet && ::isatty(STDOUT_FILENO);
  auto on_progress = [&](const quadmpc::app::SweepProgress& p) {
    std::string l = "sweep: " + std::to_string(p.done) + "/" + std::to_string(p.total) + " runs, " +
                    std::to_string(p.failed) + " failed, " + std::to_string(p.running) + " running, " +
                    clock_text(p.elapsed_s) + " elapsed";
    if (p.remaining_s) l += ", ~" + clock_text(*p.remaining_s) + " left";
    std::cout << "\r" << l << "\033[K" << std::flush;
  };
  std::function<void(const quadmpc::app::SweepProgress&)> callback;
  if (progress_line) callback = on_progress;
  const auto result = quadmpc::app::run_sweep(plan, options, callback);
  if (progress_line) std::cout << "\r\033[K";
  int failed = 0, resumed = 0, finished = 0;
  for (const auto& r : result.rows) {
    failed += !r.ok;
    resumed += r.resumed;
    finished += r.recorded;
  }
  if (result.stopped_by != 0) {
    const char* name = result.stopped_by == SIGINT ? "SIGINT" : result.stopped_by == SIGTERM ? "SIGTERM" : "a signal";
    std::cerr << "quadmpc sweep: stopped by " << name << ": " << finished << " of " << result.rows.size()
              << " runs finished and kept (the flights in progress were abandoned, nothing of them is kept); "
              << "wrote " << result.csv.string() << "; run the same command again to resume\n";
    return 128 + result.stopped_by;
  }
  std::cout << sweep_table(plan, result);
  std::cout << "wrote " << result.csv.string() << ": " << result.rows.size() << " runs";
  if (plan.shard.n > 1) std::cout << " (shard " << plan.shard.k << "/" << plan.shard.n << " of " << plan.runs.size() << ")";
  std::cout << ", " << result.rows.size() - failed << " ok, " << failed << " failed; " << result.executed
            << " run now, " << resumed << " found from before\n";
  return kExitOk;
}

int run_report(const std::string& dir, const std::string& out, bool no_figures) {
  quadmpc::app::ReportOptions options;
  options.out = out;
  options.figures = !no_figures;
  const auto r = quadmpc::app::write_report(dir, options);
  std::cout << "report of " << r.runs << " runs in " << r.variants << " variant" << (r.variants == 1 ? "" : "s")
            << ": wrote " << r.markdown.string() << ", " << r.json.string();
  for (const auto& f : r.figures) std::cout << ", " << f.filename().string();
  std::cout << "\n";
  if (!r.figures_missing.empty() && !no_figures)
    std::cerr << "quadmpc report: warning: no figures: " << r.figures_missing << "\n";
  return kExitOk;
}

int run_merge(const std::vector<std::string>& dirs, const std::string& out) {
  std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
  const std::filesystem::path target = out.empty() ? quadmpc::app::fresh_output_dir("sweep-merged") : std::filesystem::path(out);
  const auto r = quadmpc::app::merge_sweeps(paths, target);
  std::cout << "merged " << r.shards << " shards: " << r.rows << " runs, " << r.failed << " failed; wrote "
            << r.csv.string() << "\n";
  return kExitOk;
}

struct CompareCliOptions {
  std::string run, reference;
  double rtol = 1e-6, atol = 1e-9;
  std::vector<std::string> tols;
};

struct BenchCliOptions {
  CommonOptions common;
  quadmpc::app::BenchOptions bench;
  std::string controller = "mpc";  ///< mpc: the QP backends; nmpc: RTI against the linear MPC and the NLP
  int nlp_problems = 20;
  std::vector<std::string> given;  ///< the options on the command line (set after parsing)
  bool json = false, quiet = false;
};

int run_bench(const BenchCliOptions& o) {
  // The scenario and the user's --set first; then each horizon goes through the scenario
  // loader's checks like a --set of both stage horizons, so a bad N gets one error line (exit 2)
  // before anything is timed, located at --horizons with the loader's expected range.
  const std::vector<std::string>& sets = o.common.sets;
  const auto loaded = quadmpc::app::load(o.common.scenario, sets);
  for (const int N : o.bench.horizons) {
    std::vector<std::string> probe = sets;
    probe.push_back("controller.stage1.horizon=" + std::to_string(N));
    probe.push_back("controller.stage2.horizon=" + std::to_string(N));
    try {
      (void)quadmpc::app::load(o.common.scenario, probe);
    } catch (const quadmpc::InputError& e) {
      throw quadmpc::InputError("--horizons", 0, 0, "",
                                "horizon " + std::to_string(N) + ": " + e.key_path() + ": " + e.message());
    }
  }
  std::function<void(const std::string&)> progress;
  if (!o.quiet) progress = [](const std::string& line) { std::cerr << "bench: " << line << "\n"; };
  const auto given = [&](const std::string& opt) { return std::find(o.given.begin(), o.given.end(), opt) != o.given.end(); };
  if (o.controller == "nmpc") {
    for (const char* opt : {"--qps", "--repeats", "--ipopt-repeats", "--ipopt-runs", "--cold", "--slowest"})
      if (given(opt))
        throw quadmpc::InputError(opt, 0, 0, "", "not a figure of the nonlinear MPC's bench (expected it without "
                                                 "--controller nmpc, or --horizons, --runs, --nlp-problems, --json, --quiet)");
    quadmpc::app::NmpcBenchOptions n;
    n.horizons = o.bench.horizons;
    if (given("--runs")) n.runs = o.bench.end_to_end_repeats;
    n.nlp_problems = o.nlp_problems;
    const auto report = quadmpc::app::run_nmpc_bench(loaded.scenario, n, progress);
    if (o.json) std::cout << quadmpc::app::nmpc_bench_json(report).dump(2) << "\n";
    else std::cout << quadmpc::app::nmpc_bench_text(report);
    return kExitOk;
  }
  if (given("--nlp-problems"))
    throw quadmpc::InputError("--nlp-problems", 0, 0, "", "a figure of the nonlinear MPC's bench (expected --controller nmpc with it)");
  const auto report = quadmpc::app::run_bench(loaded.scenario, o.bench, progress);
  if (o.json) std::cout << quadmpc::app::bench_json(report).dump(2) << "\n";
  else std::cout << quadmpc::app::bench_text(report);
  return kExitOk;
}

int run_profile(const CommonOptions& o, const quadmpc::app::ProfileOptions& options, bool json) {
  const auto loaded = quadmpc::app::load(o.scenario, o.sets);
  if (options.standing_twin) {
    if (!quadmpc::obstacles::any_moving(loaded.scenario.obstacles))
      throw quadmpc::InputError("--standing-twin", 0, 0, "",
                                "no obstacle of " + loaded.scenario.name +
                                    " moves (expected a scenario with obstacles[i].velocity or forest.speed)");
    const auto report = quadmpc::app::profile_standing_twin(loaded.scenario, options);
    if (json) std::cout << quadmpc::app::profile_json(report).dump(2) << "\n";
    else std::cout << quadmpc::app::profile_text(report);
    return kExitOk;
  }
  const auto report = quadmpc::app::profile_scenario(loaded.scenario, options);
  if (json) std::cout << quadmpc::app::profile_json(report).dump(2) << "\n";
  else std::cout << quadmpc::app::profile_text(report);
  return kExitOk;
}

int run_compare(const CompareCliOptions& o) {
  quadmpc::app::CompareOptions options;
  options.tolerance = {o.rtol, o.atol};
  if (!(o.rtol >= 0) || !(o.atol >= 0))
    throw quadmpc::InputError("--rtol/--atol", 0, 0, "", "tolerances must be >= 0");
  for (const auto& t : o.tols) options.per_column.insert(quadmpc::app::parse_column_tolerance(t));
  const auto r = quadmpc::app::compare_runs(o.run, o.reference, options);
  const std::string tol = "rtol=" + quadmpc::io::format_double(o.rtol) + ", atol=" + quadmpc::io::format_double(o.atol) +
                          (options.per_column.empty() ? "" : " (" + std::to_string(options.per_column.size()) + " per-column)");
  if (r.scenario_difference_line)
    std::cout << "note: scenario.resolved.yaml differs from the reference's from line " << *r.scenario_difference_line
              << "\n";
  if (r.first) {
    const auto& d = *r.first;
    std::cout << "first divergence: " << (d.t.empty() ? "" : "t=" + d.t + ", ") << "row " << d.row << ", column "
              << d.column << ": run=" << d.run << ", reference=" << d.reference;
    if (d.difference == d.difference)
      std::cout << " (|difference| " << quadmpc::io::format_double(d.difference) << " > allowed "
                << quadmpc::io::format_double(d.allowed) << ")";
    std::cout << "\n";
  }
  for (const auto& n : r.summary_notes) std::cout << "note: " << n << "\n";
  for (std::size_t i = 0; i < r.summary_differences.size() && i < 5; ++i)
    std::cout << "summary.json: " << r.summary_differences[i] << "\n";
  std::string excluded;
  for (const auto& c : r.excluded) excluded += (excluded.empty() ? "" : ", ") + c;
  if (r.match()) {
    std::cout << "match: " << r.rows << " rows x " << r.columns << " columns within " << tol
              << (excluded.empty() ? "" : "; wall clock excluded: " + excluded) << "\n";
    return kExitOk;
  }
  std::cout << "MISMATCH:";
  std::string sep = " ";
  if (r.mismatched_cells > 0) {
    std::string cols;
    for (std::size_t i = 0; i < r.mismatched_columns.size() && i < 5; ++i) cols += (i ? ", " : "") + r.mismatched_columns[i];
    if (r.mismatched_columns.size() > 5) cols += ", ...";
    std::cout << sep << r.mismatched_cells << " cells in " << r.mismatched_columns.size() << " columns (" << cols
              << ") outside " << tol;
    sep = "; ";
  }
  if (r.run_rows != r.reference_rows) {
    std::cout << sep << "the run has " << r.run_rows << " rows, the reference " << r.reference_rows;
    sep = "; ";
  }
  if (!r.summary_differences.empty()) std::cout << sep << r.summary_differences.size() << " summary.json values differ";
  std::cout << "\n";
  return kExitInternal;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "quadmpc: model predictive control of a quadrotor through a forest of cylinders.\n"
      "Nonlinear 12-state plant (RK4) under wind and sensor noise, 10-state linear model at hover,\n"
      "two-stage MPC with obstacle convexification, Luenberger observer and target selector.\n"
      "Units: SI throughout (m, s, rad, N, kg)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "quadmpc 0.1.0");

  CommonOptions analyze_opts, run_opts;
  bool json = false, quiet = false;
  std::string out_dir, run_logs = "full";

  CLI::App* analyze = app.add_subcommand(
      "analyze", "Print the linear model, DARE solution P and LQR gain K, controllability and Hautus "
                 "ranks, observer gain and achieved eigenvalues, and the terminal set level c_max.");
  add_common(analyze, analyze_opts);
  analyze->add_flag("--json", json, "one JSON object on stdout (matrices as lists of rows)");

  CLI::App* run = app.add_subcommand(
      "run", "Simulate one scenario in closed loop; write log.csv, summary.json and "
             "scenario.resolved.yaml into the output folder and a short summary to stdout.");
  add_common(run, run_opts);
  run->add_option("--out", out_dir, "output folder (default: a fresh folder named after the scenario)");
  run->add_flag("--quiet", quiet, "print nothing on success");
  run->add_option("--logs", run_logs,
                  "full (default): log.csv, summary.json, scenario.resolved.yaml; none: no log.csv");

  SweepCliOptions sweep_opts;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run the cartesian product of --set value lists (key=v1,v2,...; commas inside [] or {} "
               "do not split), times --seeds, each run as `quadmpc run` in a child process, --jobs at a "
               "time. Writes DIR/runs/<run_id>/ per run and DIR/sweep.csv (index order: first axis "
               "slowest, seed fastest). Started again with the same command, it resumes: finished and "
               "failed runs are kept, only missing ones run. A failed run gets an error row and never "
               "stops the others. Exit 0 when every run has a row, failed or not.");
  add_common(sweep, sweep_opts.common);
  sweep->add_option("--seeds", sweep_opts.seeds, "seeds A..B (inclusive) or A, innermost in the product");
  sweep->add_option("--jobs", sweep_opts.jobs, "runs at once (default: the available cores)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--out", sweep_opts.out,
                    "output folder (default: ./<scenario name>-sweep-<hash of the sweep>, the same for the "
                    "same command)");
  sweep->add_option("--shard", sweep_opts.shard, "run only shard K of N (1-based): the runs with index % N == K-1");
  sweep->add_flag("--quiet", sweep_opts.quiet, "no progress line, even on a terminal (the final table is printed)");
  sweep->add_flag("--retry-failed", sweep_opts.retry_failed, "run the failed runs of a previous invocation again");
  sweep->add_option("--workers", sweep_opts.workers,
                    "threads (default): the runs of a backend that runs in threads (riccati) fly in worker "
                    "threads of this process, sharing the controller design of equal designs, the others "
                    "(ipopt) in child processes; processes: every run in a child process `quadmpc run`. "
                    "The same sweep.csv either way");
  sweep->add_option("--logs", sweep_opts.logs,
                    "full (default): every run folder keeps log.csv, summary.json and scenario.resolved.yaml; "
                    "none: no log.csv (sweep.csv is the same either way)");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand(
      "merge", "Join the output folders of the shards 1..N of one sweep into one sweep.csv, the same "
               "rows in the same order as the unsharded sweep gives.");
  merge->add_option("DIR", merge_dirs, "the shards' output folders")->required();
  merge->add_option("--out", merge_out, "output folder (default: a fresh ./sweep-merged)");

  CompareCliOptions compare_opts;
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare a run's log.csv (and summary.json) with a reference run's, column by column: "
                 "numbers match when |run - reference| <= atol + rtol |reference|, text exactly; the "
                 "wall-clock column solve_time_ms is left out. Exit 0 match, 1 mismatch (values or row "
                 "count), 2 unusable input (missing file, different columns).");
  compare->add_option("RUN_DIR", compare_opts.run, "run folder (or its log.csv)")->required();
  compare->add_option("REFERENCE_DIR", compare_opts.reference, "reference folder (or its log.csv)")->required();
  compare->add_option("--rtol", compare_opts.rtol, "relative tolerance (default 1e-6)");
  compare->add_option("--atol", compare_opts.atol, "absolute tolerance (default 1e-9)");
  compare->add_option("--tol", compare_opts.tols, "one column's tolerance, column=rtol:atol (repeatable)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  BenchCliOptions bench_opts;
  CLI::App* bench = app.add_subcommand(
      "bench", "Time the QP backends on the same QPs recorded from closed-loop runs of the scenario "
               "(both stage horizons set to each --horizons N): Ipopt, riccati and the floor (one "
               "unconstrained Riccati solve of the same size); print medians, p95 and ratios, then "
               "the whole scenario end to end with each backend. A benchmark: it prints figures and "
               "never fails on speed. Progress goes to stderr.");
  add_common(bench, bench_opts.common);
  bench->add_option("--horizons", bench_opts.bench.horizons,
                    "horizons N to record and time (default 10 30; the scenario's range of "
                    "controller.stage1.horizon)")
      ->delimiter(',');
  bench->add_option("--qps", bench_opts.bench.qps, "recorded QPs per horizon (default 100)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--repeats", bench_opts.bench.repeats,
                    "timed solves per QP for riccati and the floor, median kept (default 20)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--ipopt-repeats", bench_opts.bench.ipopt_repeats,
                    "timed solves per QP for Ipopt, median kept (default 3)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--runs", bench_opts.bench.end_to_end_repeats,
                    "whole-scenario runs with riccati, median kept (default 15)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--ipopt-runs", bench_opts.bench.ipopt_end_to_end_repeats,
                    "whole-scenario runs with Ipopt, median kept (default 3)")
      ->check(CLI::PositiveNumber);
  bench->add_flag("--cold", bench_opts.bench.cold,
                  "also solve every recorded QP from a cold start (no warm start) with riccati: iterations, "
                  "times and what did not solve, beside the warm-started figures");
  bench->add_option("--slowest", bench_opts.bench.slowest,
                    "slowest recorded QPs listed per horizon (default 5; the JSON has every QP)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--controller", bench_opts.controller,
                    "mpc (default): the QP backends as above; nmpc: the nonlinear MPC (real-time iteration) "
                    "beside the linear MPC on the scenario at each horizon (per-step wall time of the whole "
                    "controller step over a warm-up and --runs timed runs, default 3), and the full NLP solved "
                    "by Ipopt on --nlp-problems problems recorded from the RTI run")
      ->check(CLI::IsMember({"mpc", "nmpc"}));
  bench->add_option("--nlp-problems", bench_opts.nlp_problems,
                    "--controller nmpc: RTI problems per horizon solved again as the full NLP (default 20)")
      ->check(CLI::PositiveNumber);
  bench->add_flag("--json", bench_opts.json, "one JSON object on stdout");
  bench->add_flag("--quiet", bench_opts.quiet, "no progress lines on stderr");

  std::string report_dir, report_out;
  bool report_no_figures = false;
  CLI::App* report = app.add_subcommand(
      "report", "One page for a whole sweep (or merged shards): per variant (each combination of the swept "
                "keys' values) the runs, errors, goals reached, collisions, solver failures and fallbacks, and "
                "min clearance, time to goal and solve time; DIR/report/report.md with PNG figures (min "
                "clearance and time-to-goal histograms, goal rate against each numeric swept key; drawn by "
                "scripts/report_figures with /usr/bin/python3 and matplotlib) and report.json.");
  report->add_option("SWEEP_DIR", report_dir, "a folder written by quadmpc sweep or quadmpc merge")->required();
  report->add_option("--out", report_out, "output folder (default: SWEEP_DIR/report)");
  report->add_flag("--no-figures", report_no_figures, "report.md and report.json only, no PNG figures");

  CommonOptions profile_opts;
  quadmpc::app::ProfileOptions profile_options;
  bool profile_json_out = false;
  CLI::App* profile = app.add_subcommand(
      "profile", "Where one flight's time goes, by part: the controller design, the closed loop's parts "
                 "(wind, observer, planner, target selector, QP solver, the controller around it, plant, "
                 "log rows, summary) and the log text; medians over --runs flights after a warm-up "
                 "flight. A benchmark: it prints figures and never fails on speed.");
  add_common(profile, profile_opts);
  profile->add_option("--runs", profile_options.runs, "timed flights, median kept per part (default 10)")
      ->check(CLI::PositiveNumber);
  profile->add_flag("--json", profile_json_out, "one JSON object on stdout");
  profile->add_flag("--standing-twin", profile_options.standing_twin,
                    "also profile the same scenario with every obstacle standing still (velocity 0), the two "
                    "flown in turn, and print the per-step cost of the moving obstacles' per-stage halfplanes "
                    "against the standing one's shared region");

  bool schema_markdown = false;
  CLI::App* schema = app.add_subcommand(
      "schema", "Print the JSON Schema (draft 2020-12) of scenario files, from the same declaration of "
                "the keys the loader reads (types, enums, ranges, units, defaults; no unknown keys), for "
                "an editor's YAML language server or any JSON Schema validator. --markdown prints the key "
                "table of scenarios/README.md instead.");
  schema->add_flag("--markdown", schema_markdown, "the Markdown key table instead of the JSON Schema");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quadmpc: " << e.what() << " (see quadmpc --help)\n";
    return kExitInput;
  }

  try {
    if (analyze->parsed()) return run_analyze(analyze_opts, json);
    if (run->parsed()) return run_run(run_opts, out_dir, quiet, run_logs);
    if (sweep->parsed()) return run_sweep(sweep_opts);
    if (merge->parsed()) return run_merge(merge_dirs, merge_out);
    if (report->parsed()) return run_report(report_dir, report_out, report_no_figures);
    if (compare->parsed()) return run_compare(compare_opts);
    if (bench->parsed()) {
      for (const char* opt : {"--qps", "--repeats", "--ipopt-repeats", "--runs", "--ipopt-runs", "--cold", "--slowest",
                              "--nlp-problems"})
        if (bench->count(opt) > 0) bench_opts.given.push_back(opt);
      return run_bench(bench_opts);
    }
    if (profile->parsed()) return run_profile(profile_opts, profile_options, profile_json_out);
    if (schema->parsed()) {
      std::cout << (schema_markdown ? quadmpc::scenario_key_table() : quadmpc::scenario_json_schema());
      return kExitOk;
    }
  } catch (const quadmpc::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "quadmpc: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
