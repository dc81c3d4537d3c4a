// The command line as a user runs it: exit status, one error line, nothing half-written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

fs::path work_dir() { return fs::temp_directory_path() / ("quadmpc_cli_" + std::to_string(::getpid())); }

Result run(const std::string& args) {
  fs::create_directories(work_dir());
  const std::string out = (work_dir() / "stdout").string(), err = (work_dir() / "stderr").string();
  const std::string cmd = std::string(QUADMPC_BINARY) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream o(out), e(err);
  r.out.assign(std::istreambuf_iterator<char>(o), {});
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path p = work_dir() / name;
  fs::remove_all(p);
  return p;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string scenario(const std::string& name) { return std::string(QUADMPC_SOURCE_DIR) + "/scenarios/" + name; }

/// log.csv rows with the wall-clock column blanked.
std::string without_wall_clock(const fs::path& p) {
  std::ifstream in(p);
  std::string line, all;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  const auto col = std::find(header.begin(), header.end(), "solve_time_ms") - header.begin();
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    int i = 0;
    for (std::string c; std::getline(ls, c, ','); ++i) all += (i == col ? std::string("-") : c) + ",";
    all += "\n";
  }
  return all;
}

}  // namespace

TEST(Cli, HelpExplainsEverySubcommand) {
  for (const std::string cmd : {"", "run ", "analyze "}) {
    const Result r = run(cmd + "--help");
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
  EXPECT_NE(run("run --help").out.find("--set"), std::string::npos);
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("analyze --no-such-flag").status, 2);
  const Result r = run("run --set");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1);
}

TEST(Cli, BadScenarioGivesOneLineWithPositionAndNoOutput) {
  fs::create_directories(work_dir());
  const fs::path file = work_dir() / "bad.yaml";
  std::ofstream(file) << "name: x\ncontroller:\n  stage1:\n    horizn: 3\n";
  const fs::path out = fresh_dir("bad_out");
  const Result r = run("run " + file.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, file.string() +
                       ":4:5: controller.stage1.horizn: unknown key (expected one of horizon; did you mean "
                       "'horizon'?)\n");
  EXPECT_FALSE(fs::exists(out));
  // The design check too: a terminal level above c_max, located at its --set argument.
  const Result c = run("analyze --set controller.stage2.terminal_level=5");
  EXPECT_EQ(c.status, 2);
  EXPECT_EQ(lines(c.err), 1);
  EXPECT_EQ(c.err.rfind("--set:1:34: controller.stage2.terminal_level: terminal level above", 0), 0u) << c.err;
  const Result m = run("run /nonexistent/scenario.yaml");
  EXPECT_EQ(m.status, 2);
  EXPECT_EQ(lines(m.err), 1);
}

TEST(Cli, AnalyzeJsonHasTheDesign) {
  const Result r = run("analyze --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"Ac", "Bc", "A", "B", "Bd", "Q", "R", "P", "K", "controllability_rank", "hautus_rank",
                          "observer_gain", "observer_eigenvalues", "terminal_set", "discretization", "dt", "vehicle"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["controllability_rank"], 10);
  EXPECT_EQ(j["hautus_rank"], 13);
  EXPECT_EQ(j["A"].size(), 10u);
  EXPECT_EQ(j["B"][0].size(), 4u);
  EXPECT_EQ(j["observer_gain"].size(), 13u);
  EXPECT_EQ(j["observer_eigenvalues"].size(), 13u);
  EXPECT_EQ(j["discretization"], "zoh");
  EXPECT_GE(j["terminal_set"]["c_max"].get<double>(), j["terminal_set"]["c"].get<double>());
  EXPECT_FALSE(j["terminal_set"]["binding"].get<std::string>().empty());
  const Result e = run("analyze --json --set controller.discretization=euler");
  ASSERT_EQ(e.status, 0);
  EXPECT_EQ(nlohmann::json::parse(e.out)["discretization"], "euler");
  EXPECT_EQ(j["controller"], "mpc");
  // The nonlinear MPC's design is the full model's (its observer, DARE and terminal set), and says so.
  const Result n = run("analyze --json " + scenario("nmpc_cross_wind.yaml"));
  ASSERT_EQ(n.status, 0) << n.err;
  const auto nj = nlohmann::json::parse(n.out);
  EXPECT_EQ(nj["controller"], "nmpc");
  EXPECT_EQ(nj["states"], 12);
  const Result t = run("analyze " + scenario("nmpc_cross_wind.yaml"));
  EXPECT_NE(t.out.find("controller nmpc: predicts with the nonlinear rigid body"), std::string::npos) << t.out;
}

TEST(Cli, RunWritesTheThreeFilesAndTheResolvedScenarioReproducesIt) {
  const fs::path out = fresh_dir("run1");
  const Result r = run("run " + scenario("paper.yaml") + " --set duration=3 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("paper_forest"), std::string::npos);
  for (const char* f : {"log.csv", "summary.json", "scenario.resolved.yaml"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& e : fs::directory_iterator(out))  // no temporary file left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  std::ifstream sj(out / "summary.json");
  const auto summary = nlohmann::json::parse(sj);
  for (const char* key : {"reached_goal", "time_to_goal", "final_position_error", "min_clearance", "collisions",
                          "max_tilt", "max_yaw", "solver_failures", "fallbacks", "solve_time_ms", "wall_time_s",
                          "steps", "stage2_start_time", "disturbance_estimate_error", "state_estimate_rmse", "hover_position_error_rms",
                          "wind_estimate_error_rms", "tail_window_s", "tracking_cost", "name",
                          "seed"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["steps"], 30);
  const fs::path again = fresh_dir("run2");
  ASSERT_EQ(run("run " + (out / "scenario.resolved.yaml").string() + " --quiet --out " + again.string()).status, 0);
  EXPECT_EQ(without_wall_clock(out / "log.csv"), without_wall_clock(again / "log.csv"));
}

TEST(Cli, ProfilePrintsEveryPartOfAFlight) {
  const Result r = run("profile --set duration=2 --runs 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"], 20);
  EXPECT_EQ(j["runs"], 2);
  std::vector<std::string> names;
  double sum = 0.0;
  for (const auto& p : j["parts_s"]) {
    names.push_back(p["part"]);
    EXPECT_GE(p["seconds"].get<double>(), 0.0) << p["part"];
    sum += p["seconds"].get<double>();
  }
  const std::vector<std::string> expected{"controller design", "loop set-up", "wind", "observer", "planner",
                                          "target selector", "QP solver", "controller (around the solves)", "plant",
                                          "log rows", "summary", "log.csv and summary.json text"};
  EXPECT_EQ(names, expected);
  EXPECT_GT(j["parts_s"][6]["seconds"].get<double>(), 0.0);  // the QP solver did work
  EXPECT_GT(j["flight_s"].get<double>(), 0.0);
  EXPECT_GT(sum, 0.0);
  const Result t = run("profile --set duration=1 --runs 1");
  ASSERT_EQ(t.status, 0) << t.err;
  for (const char* s : {"quadmpc profile: paper_forest, 10 steps", "QP solver", "per step us", "share"})
    EXPECT_NE(t.out.find(s), std::string::npos) << s;
  const Result bad = run("profile --runs 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
}

TEST(Cli, ProfileStandingTwinComparesMovingAndStandingObstacles) {
  const std::string scenario = std::string(QUADMPC_SOURCE_DIR) + "/scenarios/moving_crossing.yaml";
  const Result r = run("profile " + scenario + " --set duration=2 --runs 1 --standing-twin --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["moving"]["scenario"], "moving_crossing");
  EXPECT_EQ(j["standing"]["scenario"], "moving_crossing (standing)");
  ASSERT_EQ(j["per_step_us"].size(), 4u);
  for (const auto& p : j["per_step_us"]) {
    const double m = p["moving"].get<double>(), st = p["standing"].get<double>();
    EXPECT_GT(m, 0.0) << p["part"];
    EXPECT_GT(st, 0.0) << p["part"];
    EXPECT_DOUBLE_EQ(p["ratio"].get<double>(), m / st) << p["part"];
  }
  const Result t = run("profile " + scenario + " --set duration=1 --runs 1 --standing-twin");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("moving / standing"), std::string::npos) << t.out;
  const Result standing = run("profile --set duration=1 --runs 1 --standing-twin");  // the paper forest stands
  EXPECT_EQ(standing.status, 2);
  EXPECT_EQ(lines(standing.err), 1) << standing.err;
  EXPECT_NE(standing.err.find("no obstacle of paper_forest moves"), std::string::npos) << standing.err;
}

TEST(Cli, BenchPrintsFiguresForEveryBackendAndRejectsBadInput) {
  // A small bench (5 QPs at N = 5, one repeat, a 3 s flight): the figures are there and sane;
  // whether one backend is faster is not a pass/fail question.
  const Result r = run("bench --set duration=3 --horizons 5 --qps 5 --repeats 1 --ipopt-repeats 1 --runs 1 --ipopt-runs 1 "
                       "--json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["horizons"].size(), 1u);
  const auto& h = j["horizons"][0];
  EXPECT_EQ(h["horizon"], 5);
  EXPECT_EQ(h["qps"], 5);
  EXPECT_EQ(h["solved_ipopt"], 5);
  EXPECT_EQ(h["solved_riccati"], 5);
  EXPECT_EQ(h["u0_agree"], 5);
  EXPECT_LE(h["max_u0_difference"].get<double>(), 1e-5);
  EXPECT_GT(h["ratio_per_qp_median"].get<double>(), 0.0);
  EXPECT_LE(h["ratio_per_qp_min"].get<double>(), h["ratio_per_qp_p5"].get<double>());
  EXPECT_LE(h["ratio_per_qp_p5"].get<double>(), h["ratio_per_qp_median"].get<double>());
  for (const char* backend : {"ipopt", "riccati", "floor"}) {
    EXPECT_GT(h[backend]["median_us"].get<double>(), 0.0) << backend;
    EXPECT_GE(h[backend]["p95_us"].get<double>(), h[backend]["median_us"].get<double>()) << backend;
  }
  ASSERT_EQ(j["end_to_end"].size(), 2u);
  EXPECT_EQ(j["end_to_end"][0]["backend"], "ipopt");
  EXPECT_EQ(j["end_to_end"][1]["backend"], "riccati");
  EXPECT_EQ(j["end_to_end"][1]["steps"], 30);
  // Without --cold: no cold figures; every QP listed with its event and warm solve; the closed
  // loop's steps timed (a 3 s flight at dt 0.1 s: 30 solves).
  EXPECT_FALSE(h.contains("riccati_cold"));
  ASSERT_EQ(h["per_qp"].size(), 5u);
  EXPECT_EQ(h["per_qp"][0]["step"], 0);
  EXPECT_EQ(h["per_qp"][0]["event"], "first step");
  EXPECT_EQ(h["per_qp"][0]["active_set_changes"], -1);  // no warm start at step 0
  for (const auto& q : h["per_qp"]) EXPECT_EQ(q["warm_status"], "solved");
  EXPECT_EQ(h["closed_loop"]["steps"], 30);
  EXPECT_GT(h["closed_loop"]["median_ms"].get<double>(), 0.0);
  EXPECT_GE(h["closed_loop"]["max_ms"].get<double>(), h["closed_loop"]["p95_ms"].get<double>());
  EXPECT_EQ(h["closed_loop"]["iteration_limit"], 0);
  EXPECT_EQ(h["iterations_riccati"]["max"].get<int>(), [&] {
    int m = 0;
    for (const auto& q : h["per_qp"]) m = std::max(m, q["warm_iterations"].get<int>());
    return m;
  }());
  // --cold: every QP also solved from a cold start, and the step-0 QP (cold in the loop as well)
  // takes the same iterations either way.
  const Result c = run("bench --set duration=3 --horizons 5 --qps 5 --repeats 1 --ipopt-repeats 1 --runs 1 "
                       "--ipopt-runs 1 --cold --json --quiet");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto cj = nlohmann::json::parse(c.out);
  const auto& ch = cj["horizons"][0];
  EXPECT_EQ(ch["solved_riccati_cold"], 5);
  EXPECT_GT(ch["riccati_cold"]["median_us"].get<double>(), 0.0);
  for (const auto& q : ch["per_qp"]) EXPECT_EQ(q["cold_status"], "solved");
  EXPECT_EQ(ch["per_qp"][0]["cold_iterations"], ch["per_qp"][0]["warm_iterations"]);
  // The full model's QPs (12 states) are recorded with its own design and solved by both.
  const Result f = run("bench --set controller.model=full --set duration=3 --horizons 5 --qps 5 --repeats 1 "
                       "--ipopt-repeats 1 --runs 1 --ipopt-runs 1 --json --quiet");
  ASSERT_EQ(f.status, 0) << f.err;
  const auto fj = nlohmann::json::parse(f.out);
  const auto& fh = fj["horizons"][0];
  EXPECT_EQ(fh["qps"], 5);
  EXPECT_EQ(fh["u0_agree"], 5);
  // The text form names every figure the issue asks for.
  const Result t = run("bench --set duration=2 --horizons 5 --qps 2 --repeats 1 --ipopt-repeats 1 --runs 1 --ipopt-runs 1");
  ASSERT_EQ(t.status, 0) << t.err;
  for (const char* s : {"median", "p95", "ipopt", "riccati", "floor", "ratio ipopt/riccati", "riccati/floor", "per-QP ratio",
                        "warm-started as in the loop", "not solved", "by event", "slowest (warm)",
                        "closed loop, second run", "first step", "whole scenario"})
    EXPECT_NE(t.out.find(s), std::string::npos) << s;
  EXPECT_NE(t.err.find("bench: recording"), std::string::npos);  // progress on stderr
  // Bad input: one line, exit 2, before anything is timed.
  for (const std::string bad : {"bench --horizons 0", "bench --qps -1", "bench --horizons 100000",
                                "bench --set controller.solver=fast"}) {
    const Result b = run(bad);
    EXPECT_EQ(b.status, 2) << bad;
    EXPECT_EQ(lines(b.err), 1) << bad << ": " << b.err;
    EXPECT_EQ(b.out, "") << bad;
  }
  // A bad horizon is located at --horizons and names the loader's range.
  const Result bh = run("bench --horizons 10,500");
  EXPECT_EQ(bh.status, 2);
  EXPECT_EQ(bh.err,
            "--horizons:0:0: horizon 500: controller.stage1.horizon: out of range (expected 1 to 200 "
            "steps, got 500)\n");
}

TEST(Cli, BenchComparesTheNonlinearMpcWithTheLinearOneAndTheFullNlp) {
  // A 3 s flight in the 9 m/s^2 cross wind at N = 30: both controllers' step times, and three RTI
  // problems solved again as the full NLP by Ipopt, which is slower than the RTI step. (At N = 10
  // the NLP of step 10 is infeasible, its terminal set out of reach of the rigid body: the bench
  // lists it under "not solved".)
  const std::string scenario = std::string(QUADMPC_SOURCE_DIR) + "/scenarios/nmpc_cross_wind.yaml";
  const Result r = run("bench " + scenario + " --controller nmpc --set duration=3 --horizons 30 --runs 1 "
                       "--nlp-problems 3 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["horizons"].size(), 1u);
  const auto& h = j["horizons"][0];
  EXPECT_EQ(h["horizon"], 30);
  for (const char* c : {"mpc_step", "rti_step"}) {
    EXPECT_EQ(h[c]["steps"], 30) << c;
    EXPECT_GT(h[c]["median_us"].get<double>(), 0.0) << c;
    EXPECT_GE(h[c]["max_us"].get<double>(), h[c]["p95_us"].get<double>()) << c;
  }
  EXPECT_EQ(h["nlp"]["problems"], 3);
  EXPECT_EQ(h["nlp"]["solved"], 3) << h["nlp"]["unsolved"];
  EXPECT_GT(h["nlp"]["nlp_over_rti_median"].get<double>(), 1.0);
  EXPECT_LT(h["nlp"]["max_u0_difference"].get<double>(), 10.0);  // [N], finite and within the rotor range
  const Result t = run("bench " + scenario + " --controller nmpc --set duration=2 --horizons 10 --runs 1 --nlp-problems 2");
  ASSERT_EQ(t.status, 0) << t.err;
  for (const char* s : {"linear MPC step", "RTI step", "RTI / MPC", "full NLP by Ipopt", "NLP / RTI"})
    EXPECT_NE(t.out.find(s), std::string::npos) << s;
  // Options of the other bench: one line, exit 2.
  for (const std::string bad : {"bench --controller nmpc --cold", "bench --controller nmpc --qps 3",
                                "bench --nlp-problems 3", "bench --controller fast"}) {
    const Result b = run(bad);
    EXPECT_EQ(b.status, 2) << bad;
    EXPECT_EQ(lines(b.err), 1) << bad << ": " << b.err;
    EXPECT_EQ(b.out, "") << bad;
  }
}

namespace {

/// Exit 2, exactly one line on stderr that contains `expected`, nothing on stdout.
void expect_one_line_error(const Result& r, const std::string& expected) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(Cli, OutNamingAnExistingFileOrAnUncreatableFolderIsBadInput) {
  const fs::path file = work_dir() / "a_file";
  fs::create_directories(work_dir());
  std::ofstream(file) << "keep me\n";
  expect_one_line_error(run("run --quiet --out " + file.string()),
                        "--out:0:0: cannot write the run into '" + file.string() + "' (expected a folder");
  std::ifstream in(file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "keep me\n");  // untouched
  const fs::path below_file = file / "run";
  expect_one_line_error(run("run --quiet --out " + below_file.string()),
                        "--out:0:0: cannot create the output folder '" + below_file.string() + "'");
}

TEST(Cli, TooManyControlStepsAreReportedAtTheKeyTheUserSet) {
  const fs::path out = fresh_dir("too_many_steps");
  expect_one_line_error(run("run --quiet --set duration=1e9 --out " + out.string()),
                        "--set:1:10: duration: too many control steps (expected duration / controller.dt <= 1000000");
  expect_one_line_error(run("run --quiet --set controller.dt=1e-9 --out " + out.string()),
                        "--set:1:15: controller.dt: too many control steps");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ADesignFailureIsLocatedAtTheKeyThatCausedIt) {
  // A period so short that the DARE is singular whatever the weights: the period's fault.
  expect_one_line_error(run("analyze --set duration=0.005 --set controller.dt=1e-8"),
                        "--set:2:15: controller.dt: no stabilising Riccati solution at this control period");
  // Weights that break the DARE on a sound model: located at the weight the user set.
  expect_one_line_error(run("analyze --set controller.weights.input=1e-300"),
                        "--set:1:26: controller.weights: no stabilising Riccati solution for these weights");
}

TEST(Cli, SchemaPrintsTheJsonSchemaAndTheKeyTable) {
  const Result json = run("schema");
  EXPECT_EQ(json.status, 0) << json.err;
  const auto schema = nlohmann::json::parse(json.out);
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  const Result md = run("schema --markdown");
  EXPECT_EQ(md.status, 0) << md.err;
  EXPECT_EQ(md.out.rfind("| key | type | unit | default | constraint | meaning |\n", 0), 0u);
  EXPECT_NE(md.out.find("| `controller.dt` | number | s | `0.1` | in (0, 1] |"), std::string::npos);
}

}  // namespace

namespace {

TEST(Cli, AnalyzeJsonPrintsTheKalmanCovariancesAndGain) {
  const Result r = run("analyze --json --set observer.design=kalman --set noise.position_std=0.05");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("observer_design"), "kalman");
  const auto& W = j.at("observer_process_covariance");
  const auto& V = j.at("observer_measurement_covariance");
  const auto& L = j.at("observer_gain");
  ASSERT_EQ(W.size(), 13u);
  ASSERT_EQ(W[0].size(), 13u);
  ASSERT_EQ(V.size(), 10u);
  ASSERT_EQ(V[0].size(), 10u);
  ASSERT_EQ(L.size(), 13u);
  ASSERT_EQ(L[0].size(), 10u);
  EXPECT_DOUBLE_EQ(V[0][0].get<double>(), 0.05 * 0.05);
  EXPECT_DOUBLE_EQ(V[5][5].get<double>(), 1e-8);  // the floor (1e-4)^2 for a noise of 0
  EXPECT_DOUBLE_EQ(W[12][12].get<double>(), 0.05 * 0.05 * 0.1);
  // Predictor form: every eigenvalue of A_aug - L C inside the unit circle.
  for (const auto& z : j.at("observer_eigenvalues")) EXPECT_LT(std::hypot(z[0].get<double>(), z[1].get<double>()), 1.0);
}

}  // namespace
