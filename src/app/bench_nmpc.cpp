// `quadmpc bench --controller nmpc`: the real-time iteration against the linear MPC and against
// the full NLP solved by Ipopt (include/quadmpc/app/bench.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/bench_common.hpp"
#include "quadmpc/app/bench.hpp"
#include "quadmpc/common/statistics.hpp"
#include "quadmpc/mpc/nmpc_controller.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "quadmpc/solvers/nlp_solver.hpp"

namespace quadmpc::app {
namespace {

using bench_detail::fmt;

constexpr int NX = kFullStates;
using Clock = std::chrono::steady_clock;

Scenario variant(Scenario s, int N, ControllerKind type) {
  s.controller.model = ControllerModel::kFull;
  s.controller.type = type;
  if (type == ControllerKind::kNmpc) {
    s.controller.tilt_compensation = false;
    s.controller.attitude_compensation = false;
  }
  s.controller.stage1_horizon = N;
  s.controller.stage2_horizon = N;
  return s;
}

/// A problem the RTI met: its QP (costs and constraints; the NLP ignores the dynamics rows), the
/// warm start the RTI was given, the wind estimate, and the RTI's first input and step time.
struct RecordedProblem {
  ocp::BasicOcpQp<NX> qp;
  ocp::BasicOcpSolution<NX> start;
  bool has_start = false;
  DisturbanceVector d_hat = DisturbanceVector::Zero();
  InputVector u0 = InputVector::Zero();
  double rti_us = 0.0;
  int step = 0;
};

/// Flies s once (warm-up) and `runs` times more, collecting every step's controller time of
/// the timed runs; `record` (may be null) gets the RTI problems of the last timed run at `every`
/// steps.
StepTimes fly(const Scenario& s, int runs, int every, std::vector<RecordedProblem>* record) {
  const auto design = sim::design_controller<NX>(s);
  StepTimes out;
  std::vector<double> all, first;
  for (int run = 0; run <= runs; ++run) {
    const bool timed = run > 0, last = run == runs;
    int step = 0;
    const auto r = sim::run_closed_loop<NX>(s, design, [&](const sim::LogRow& row, const mpc::BasicController<NX>& c) {
      if (record && last && step % every == 0 && row.input_source == mpc::InputSource::kOptimal && c.last_qp()) {
        RecordedProblem p;
        p.qp = *c.last_qp();
        if (const auto* w = c.last_qp_warm_start()) p.start = *w, p.has_start = true;
        p.d_hat = row.d_hat;
        p.u0 = row.F - InputVector::Constant(design.params.hover_force());
        p.rti_us = 1e3 * row.controller_time_ms;
        p.step = step;
        record->push_back(std::move(p));
      }
      ++step;
    });
    if (!timed) continue;
    for (std::size_t k = 0; k < r.log.size(); ++k) {
      all.push_back(1e3 * r.log[k].controller_time_ms);
      if (k == 0) first.push_back(1e3 * r.log[k].controller_time_ms);
    }
    out.reached_goal = r.summary.reached_goal;
    out.collisions = r.summary.collisions;
    out.solver_failures = r.summary.solver_failures;
    out.fallbacks = r.summary.fallbacks;
    out.final_position_error = r.summary.final_position_error;
    out.steps = static_cast<int>(r.log.size());
  }
  if (!all.empty()) {
    out.median_us = percentile(all, 0.5);
    out.p95_us = percentile(all, 0.95);
    out.max_us = *std::max_element(all.begin(), all.end());
    out.first_step_us = percentile(first, 0.5);
  }
  return out;
}

}  // namespace

NmpcBenchReport run_nmpc_bench(const Scenario& s, const NmpcBenchOptions& o,
                               const std::function<void(const std::string&)>& progress) {
  NmpcBenchReport report;
  report.scenario = s.name;
  solvers::SolverSettings nlp_settings;
  nlp_settings.max_iterations = 3000;
  const auto nlp = solvers::make_ipopt_nlp_solver(nlp_settings);
  for (const int N : o.horizons) {
    NmpcHorizonBench h;
    h.horizon = N;
    const Scenario linear = variant(s, N, ControllerKind::kMpc), rti = variant(s, N, ControllerKind::kNmpc);
    const int steps = static_cast<int>(s.control_steps());
    const int every = std::max(1, steps / std::max(1, o.nlp_problems));
    if (progress) progress("N = " + std::to_string(N) + ": linear MPC, " + std::to_string(o.runs + 1) + " runs");
    h.mpc = fly(linear, o.runs, every, nullptr);
    if (progress) progress("N = " + std::to_string(N) + ": nonlinear MPC (RTI), " + std::to_string(o.runs + 1) + " runs");
    std::vector<RecordedProblem> problems;
    h.rti = fly(rti, o.runs, every, &problems);
    h.rti_over_mpc_median = h.mpc.median_us > 0.0 ? h.rti.median_us / h.mpc.median_us : 0.0;

    if (progress) progress("N = " + std::to_string(N) + ": " + std::to_string(problems.size()) + " full NLPs (Ipopt)");
    const model::NonlinearModel dynamics(plant::QuadrotorParams::from(s.vehicle, s.gravity), s.controller.dt,
                                         s.controller.nmpc.substeps);
    std::vector<double> times, its, rti_times, ratios;
    ocp::BasicOcpSolution<NX> sol;
    for (const auto& p : problems) {
      const auto a = Clock::now();
      const solvers::SolveResult r = nlp->solve(p.qp, dynamics, p.d_hat, p.has_start ? &p.start : nullptr, sol);
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
      ++h.nlp_problems;
      if (!r.ok()) {
        h.nlp_unsolved.push_back("step " + std::to_string(p.step) + ": " + bench_detail::status_text(r) +
                                 (r.detail.empty() ? "" : " (" + r.detail + ")"));
        continue;
      }
      ++h.nlp_solved;
      times.push_back(us);
      its.push_back(r.iterations);
      rti_times.push_back(p.rti_us);
      if (p.rti_us > 0.0) ratios.push_back(us / p.rti_us);
      h.max_u0_difference = std::max(h.max_u0_difference, (sol.u[0] - p.u0).cwiseAbs().maxCoeff());
    }
    h.nlp = bench_detail::stats(times);
    h.nlp_iterations = bench_detail::iteration_stats(its);
    if (!times.empty()) {
      h.rti_at_nlp_steps_median_us = percentile(rti_times, 0.5);
      if (!ratios.empty()) h.nlp_over_rti_median = percentile(ratios, 0.5);
    }
    report.horizons.push_back(h);
  }
  return report;
}

std::string nmpc_bench_text(const NmpcBenchReport& r) {
  std::string o = "quadmpc bench --controller nmpc: " + r.scenario +
                  " (controller.model full; per-step wall time of the controller's whole step, every step of the "
                  "timed runs)\n\n";
  o += "   N | linear MPC step [us] p50 / p95 / max / first | RTI step [us] p50 / p95 / max / first | RTI / MPC p50\n";
  for (const auto& h : r.horizons) {
    o += fmt("%4.0f", h.horizon) + " | " + fmt("%8.1f", h.mpc.median_us) + " / " + fmt("%7.1f", h.mpc.p95_us) + " / " +
         fmt("%7.1f", h.mpc.max_us) + " / " + fmt("%7.1f", h.mpc.first_step_us) + "        | " +
         fmt("%7.1f", h.rti.median_us) + " / " + fmt("%7.1f", h.rti.p95_us) + " / " + fmt("%7.1f", h.rti.max_us) + " / " +
         fmt("%7.1f", h.rti.first_step_us) + "  | " + fmt("%5.2f", h.rti_over_mpc_median) + "x\n";
  }
  o += "\n   N | outcome (linear MPC | RTI): goal, collisions, solver failures, fallbacks, final error\n";
  for (const auto& h : r.horizons) {
    const auto line = [](const StepTimes& t) {
      return std::string(t.reached_goal ? "goal" : "NO goal") + ", " + std::to_string(t.collisions) + ", " +
             std::to_string(t.solver_failures) + ", " + std::to_string(t.fallbacks) + ", " + fmt("%.2e", t.final_position_error) + " m";
    };
    o += fmt("%4.0f", h.horizon) + " | " + line(h.mpc) + " | " + line(h.rti) + "\n";
  }
  o += "\n   N | full NLP by Ipopt, from the RTI's warm start: solved / problems | time [us] p50 / p95 / max | "
       "iterations p50 / max | NLP / RTI step p50 (per problem) | max |u0_RTI - u0_NLP| [N]\n";
  for (const auto& h : r.horizons) {
    o += fmt("%4.0f", h.horizon) + " | " + std::to_string(h.nlp_solved) + " / " + std::to_string(h.nlp_problems) + " | " +
         fmt("%.0f", h.nlp.median_us) + " / " + fmt("%.0f", h.nlp.p95_us) + " / " + fmt("%.0f", h.nlp.max_us) + " | " +
         fmt("%.0f", h.nlp_iterations.median) + " / " + std::to_string(h.nlp_iterations.max) + " | " +
         fmt("%.0f", h.nlp_over_rti_median) + "x | " + fmt("%.3g", h.max_u0_difference) + "\n";
    for (const auto& u : h.nlp_unsolved) o += "       not solved: " + u + "\n";
  }
  return o;
}

nlohmann::json nmpc_bench_json(const NmpcBenchReport& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["units"] = {{"time", "us"}, {"u0_difference", "N"}, {"final_position_error", "m"}};
  const auto steps = [](const StepTimes& t) {
    return nlohmann::json{{"steps", t.steps}, {"median_us", t.median_us}, {"p95_us", t.p95_us}, {"max_us", t.max_us},
                          {"first_step_us", t.first_step_us}, {"reached_goal", t.reached_goal},
                          {"collisions", t.collisions}, {"solver_failures", t.solver_failures},
                          {"fallbacks", t.fallbacks}, {"final_position_error", t.final_position_error}};
  };
  for (const auto& h : r.horizons) {
    j["horizons"].push_back({{"horizon", h.horizon},
                             {"mpc_step", steps(h.mpc)},
                             {"rti_step", steps(h.rti)},
                             {"rti_over_mpc_median", h.rti_over_mpc_median},
                             {"nlp", {{"problems", h.nlp_problems}, {"solved", h.nlp_solved},
                                      {"median_us", h.nlp.median_us}, {"p95_us", h.nlp.p95_us},
                                      {"max_us", h.nlp.max_us}, {"iterations_median", h.nlp_iterations.median},
                                      {"iterations_max", h.nlp_iterations.max},
                                      {"rti_at_the_same_steps_median_us", h.rti_at_nlp_steps_median_us},
                                      {"nlp_over_rti_median", h.nlp_over_rti_median},
                                      {"max_u0_difference", h.max_u0_difference},
                                      {"unsolved", h.nlp_unsolved}}}});
  }
  return j;
}

}  // namespace quadmpc::app
