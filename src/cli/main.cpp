// quadmpc: command line. The only place that prints. Exit status: 0 done, 2 bad input or
// usage, 1 internal failure.
#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "quadmpc/app/commands.hpp"
#include "quadmpc/common/error.hpp"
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
  const auto design = quadmpc::sim::design_controller(loaded.scenario, loaded.locations);
  if (json) std::cout << quadmpc::app::analysis_json(loaded.scenario, design).dump(2) << "\n";
  else std::cout << quadmpc::app::analysis_text(loaded.scenario, design);
  return kExitOk;
}

int run_run(const CommonOptions& o, const std::string& out, bool quiet) {
  const auto loaded = quadmpc::app::load(o.scenario, o.sets);
  const auto design = quadmpc::sim::design_controller(loaded.scenario, loaded.locations);
  const auto result = quadmpc::sim::run_closed_loop(loaded.scenario, design);
  const std::filesystem::path dir = out.empty() ? quadmpc::app::fresh_output_dir(loaded.scenario.name) : std::filesystem::path(out);
  quadmpc::app::write_run(dir, loaded.scenario, result);
  if (!quiet) std::cout << quadmpc::app::summary_text(result.summary, dir);
  return kExitOk;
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
  std::string out_dir;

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
    if (run->parsed()) return run_run(run_opts, out_dir, quiet);
  } catch (const quadmpc::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "quadmpc: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
