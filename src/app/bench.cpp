#include "quadmpc/app/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>

#include "quadmpc/common/statistics.hpp"
#include "app/bench_common.hpp"
#include "quadmpc/sim/closed_loop.hpp"
#include "quadmpc/sim/controller_design.hpp"
#include "quadmpc/sim/record_qps.hpp"
#include "quadmpc/solvers/qp_solver.hpp"

namespace quadmpc::app {
namespace {

using bench_detail::fmt;
using bench_detail::iteration_stats;
using bench_detail::stats;
using bench_detail::status_text;

using Clock = std::chrono::steady_clock;
constexpr double kU0RelativeTolerance = 1e-5;

double elapsed_us(Clock::time_point a) {
  return std::chrono::duration<double, std::micro>(Clock::now() - a).count();
}

double median(const std::vector<double>& v) { return percentile(v, 0.5); }

std::string backend_name(SolverKind kind) { return std::string(enum_name(kind)); }

Scenario with_horizon(Scenario s, int N) {
  s.controller.stage1_horizon = N;
  s.controller.stage2_horizon = N;
  return s;
}

/// Median wall time of `repeats` calls of f [us].
template <typename F>
double median_us(int repeats, F&& f) {
  std::vector<double> t(static_cast<std::size_t>(repeats));
  for (auto& ti : t) {
    const auto a = Clock::now();
    f();
    ti = elapsed_us(a);
  }
  return median(t);
}

struct Timed {
  double us = 0.0;  ///< median over the repeats
  solvers::SolveResult result;
};

/// rec's QP timed with the warm start the loop gave it, or (cold) with none.
template <int NX>
Timed time_solve(solvers::BasicQpSolver<NX>& solver, const sim::BasicRecordedQp<NX>& rec,
                 ocp::BasicOcpSolution<NX>& sol, int repeats, bool cold = false) {
  Timed out;
  const ocp::BasicOcpSolution<NX>* ws = !cold && rec.warm_start ? &*rec.warm_start : nullptr;
  out.us = median_us(repeats, [&] { out.result = solver.solve(rec.qp, ws, sol); });
  return out;
}

EndToEnd end_to_end(const Scenario& base, SolverKind kind, int repeats) {
  Scenario s = base;
  s.controller.solver = kind;
  EndToEnd e;
  e.backend = backend_name(kind);
  e.runs = repeats;
  std::vector<double> wall, loop;
  for (int i = 0; i < repeats; ++i) {
    const auto a = Clock::now();
    const sim::RunResult r = sim::run_scenario(s);  // design and flight
    wall.push_back(elapsed_us(a) * 1e-6);
    loop.push_back(r.summary.wall_time_s);
    e.steps = r.summary.steps;
    e.reached_goal = r.summary.reached_goal;
    e.collisions = r.summary.collisions;
    e.final_position_error = r.summary.final_position_error;
  }
  e.wall_s = median(wall);
  e.loop_s = median(loop);
  return e;
}

/// What the loop was doing at a recorded step (the events the slow QPs are sorted by).
template <int NX>
std::string qp_event(const sim::BasicRecordedQp<NX>& rec) {
  if (rec.step == 0) return "first step";
  if (rec.terminal_relaxed) return "terminal set relaxed";
  if (rec.stage_switch) return "stage switch";
  if (!rec.warm_start) return "no warm start";
  return rec.stage == 2 ? "stage 2" : "stage 1";
}

/// Inequalities active (multiplier > kActive) in exactly one of the warm start and the solution.
template <int NX>
int active_set_changes(const ocp::BasicOcpSolution<NX>& ws, const ocp::BasicOcpSolution<NX>& sol) {
  constexpr double kActive = 1e-6;
  int changes = 0;
  const auto count = [&](const auto& a, const auto& b) {
    for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
      for (Eigen::Index i = 0; i < a[k].size() && i < b[k].size(); ++i) {
        changes += (a[k](i) > kActive) != (b[k](i) > kActive);
      }
    }
  };
  count(ws.mu_x_lb, sol.mu_x_lb);
  count(ws.mu_x_ub, sol.mu_x_ub);
  count(ws.mu_u_lb, sol.mu_u_lb);
  count(ws.mu_u_ub, sol.mu_u_ub);
  count(ws.mu_g, sol.mu_g);
  changes += (ws.mu_terminal > kActive) != (sol.mu_terminal > kActive);
  return changes;
}

/// Runs sN in closed loop (after the warm-up run record_qps made) and keeps each step's solve time.
template <int NX>
ClosedLoopTail closed_loop_tail(const Scenario& sN, const sim::BasicControllerDesign<NX>& design) {
  ClosedLoopTail tail;
  std::vector<double> ms;
  int k = 0;
  const sim::RunResult r = sim::run_closed_loop<NX>(sN, design, [&](const sim::LogRow& row, const auto&) {
    if (row.solved_qp) {
      ms.push_back(row.solve_time_ms);
      if (k == 0) tail.first_step_ms = row.solve_time_ms;
      if (row.solve_time_ms >= tail.max_ms) {
        tail.max_ms = row.solve_time_ms;
        tail.worst_step = k;
      }
      tail.iteration_limit += row.solver_status == solvers::SolveStatus::kIterationLimit;
    }
    ++k;
  });
  tail.steps = static_cast<int>(ms.size());
  tail.median_ms = median(ms);
  tail.p95_ms = percentile(ms, 0.95);
  tail.failed_solves = r.summary.solver_failures;
  tail.fallbacks = r.summary.fallbacks;
  tail.terminal_relaxed = r.summary.terminal_relaxed_steps;
  return tail;
}

}  // namespace

template <int NX>
InputVector BasicUnconstrainedRiccati<NX>::solve(const ocp::BasicOcpQp<NX>& qp) {
  const int N = qp.horizon;
  const auto n1 = static_cast<std::size_t>(N + 1);
  if (P_.size() < n1) {
    P_.resize(n1);
    p_.resize(n1);
    K_.resize(n1);
    k_.resize(n1);
  }
  // Backward: cost-to-go x'P x / 2 + p'x; u = K x + k. Fixed-size lazy products throughout.
  P_[static_cast<std::size_t>(N)] = qp.stages[static_cast<std::size_t>(N)].Q;
  p_[static_cast<std::size_t>(N)] = qp.stages[static_cast<std::size_t>(N)].q;
  for (int k = N - 1; k >= 0; --k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& st = qp.stages[kk];
    const StateMatrix& Pn = P_[kk + 1];
    StateVector v = p_[kk + 1];
    v.noalias() += Pn.lazyProduct(st.b);
    Eigen::Matrix<double, kInputs, kStates> BP;
    BP.noalias() = st.B.transpose().lazyProduct(Pn);
    InputWeightMatrix H = st.R;
    H.noalias() += BP.lazyProduct(st.B);
    GainMatrix M;
    M.noalias() = BP.lazyProduct(st.A);
    InputVector g = st.r;
    g.noalias() += st.B.transpose().lazyProduct(v);
    const Eigen::LLT<InputWeightMatrix> llt(H);
    K_[kk] = -llt.solve(M);
    k_[kk] = -llt.solve(g);
    StateMatrix PA;
    PA.noalias() = Pn.lazyProduct(st.A);
    P_[kk] = st.Q;
    P_[kk].noalias() += st.A.transpose().lazyProduct(PA);
    P_[kk].noalias() += M.transpose().lazyProduct(K_[kk]);
    p_[kk] = st.q;
    p_[kk].noalias() += st.A.transpose().lazyProduct(v);
    p_[kk].noalias() += M.transpose().lazyProduct(k_[kk]);
  }
  // Forward rollout.
  StateVector x = qp.x0;
  InputVector u0 = InputVector::Zero();
  for (int k = 0; k < N; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const auto& st = qp.stages[kk];
    InputVector u = k_[kk];
    u.noalias() += K_[kk].lazyProduct(x);
    if (k == 0) u0 = u;
    StateVector xn = st.b;
    xn.noalias() += st.A.lazyProduct(x);
    xn.noalias() += st.B.lazyProduct(u);
    x = xn;
  }
  return u0;
}

template class BasicUnconstrainedRiccati<kPaperStates>;
template class BasicUnconstrainedRiccati<kFullStates>;

namespace {

/// Records o.qps QPs of sN (horizon N in both stages) with its NX-state design and times the
/// backends and the floor on them.
template <int NX>
HorizonBench bench_horizon(const Scenario& sN, int N, const BenchOptions& o, const solvers::SolverSettings& settings,
                           const std::function<void(const std::string&)>& say) {
  const sim::BasicControllerDesign<NX> design = sim::design_controller<NX>(sN);
  const std::vector<sim::BasicRecordedQp<NX>> qps = sim::record_qps(sN, design, o.qps);
  HorizonBench h;
  h.horizon = N;
  h.qps = static_cast<int>(qps.size());
  h.cold = o.cold;
  auto ipopt = solvers::make_solver<NX>(SolverKind::kIpopt, settings);
  auto riccati = solvers::make_solver<NX>(SolverKind::kRiccati, settings);
  BasicUnconstrainedRiccati<NX> floor;
  std::vector<double> t_ipopt, t_riccati, t_floor, t_cold, its_r, its_cold;
  double it_i = 0.0;
  ocp::BasicOcpSolution<NX> sol_i, sol_r, sol_c;
  say(std::string("timing Ipopt, riccati") + (o.cold ? " (warm and cold)" : "") + " and the floor on them");
  for (const auto& rec : qps) {
    const Timed ti = time_solve(*ipopt, rec, sol_i, o.ipopt_repeats);
    const Timed tr = time_solve(*riccati, rec, sol_r, o.repeats);
    volatile double sink = 0.0;  // keeps the floor's result alive
    const double tf = median_us(o.repeats, [&] { sink = sink + floor.solve(rec.qp)(0); });
    t_ipopt.push_back(ti.us);
    t_riccati.push_back(tr.us);
    t_floor.push_back(tf);
    it_i += ti.result.iterations;
    its_r.push_back(tr.result.iterations);
    h.solved_ipopt += ti.result.ok();
    h.solved_riccati += tr.result.ok();
    QpTiming q;
    q.step = rec.step;
    q.stage = rec.stage;
    q.event = qp_event(rec);
    if (rec.warm_start) q.active_set_changes = active_set_changes(*rec.warm_start, sol_r);
    q.warm_us = tr.us;
    q.warm_iterations = tr.result.iterations;
    q.warm_status = status_text(tr.result);
    if (o.cold) {
      const Timed tc = time_solve(*riccati, rec, sol_c, o.repeats, /*cold=*/true);
      t_cold.push_back(tc.us);
      its_cold.push_back(tc.result.iterations);
      h.solved_riccati_cold += tc.result.ok();
      q.cold_us = tc.us;
      q.cold_iterations = tc.result.iterations;
      q.cold_status = status_text(tc.result);
    }
    h.per_qp.push_back(std::move(q));
    if (ti.result.ok() && tr.result.ok()) {
      const double d = (sol_r.u[0] - sol_i.u[0]).template lpNorm<Eigen::Infinity>() /
                       std::max(1.0, sol_i.u[0].template lpNorm<Eigen::Infinity>());
      h.max_u0_difference = std::max(h.max_u0_difference, d);
      h.u0_agree += d <= kU0RelativeTolerance;
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(qps.size()));
  h.mean_iterations_ipopt = it_i / n;
  double it_r = 0.0;
  for (double it : its_r) it_r += it;  // in the order the QPs were solved
  h.mean_iterations_riccati = it_r / n;
  h.ipopt = stats(t_ipopt);
  h.riccati = stats(t_riccati);
  h.floor = stats(t_floor);
  h.iterations_riccati = iteration_stats(its_r);
  h.riccati_cold = stats(t_cold);
  h.iterations_riccati_cold = iteration_stats(its_cold);
  say("the whole closed loop at N = " + std::to_string(N) + " again, every step's solve timed");
  h.loop = closed_loop_tail<NX>(sN, design);
  std::vector<double> ratios;
  for (std::size_t i = 0; i < t_ipopt.size(); ++i) {
    if (t_riccati[i] > 0.0) ratios.push_back(t_ipopt[i] / t_riccati[i]);
  }
  if (!ratios.empty()) {
    h.ratio_per_qp_median = median(ratios);
    h.ratio_per_qp_p5 = percentile(ratios, 0.05);
    h.ratio_per_qp_min = *std::min_element(ratios.begin(), ratios.end());
  }
  return h;
}

}  // namespace

BenchReport run_bench(const Scenario& s, const BenchOptions& o,
                      const std::function<void(const std::string&)>& progress) {
  BenchReport report;
  report.scenario = s.name;
  report.slowest = o.slowest;
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  solvers::SolverSettings settings;
  settings.max_iterations = s.controller.max_iterations;
  for (const int N : o.horizons) {
    const Scenario sN = with_horizon(s, N);
    say("recording " + std::to_string(o.qps) + " QPs at N = " + std::to_string(N) + " (" +
        backend_name(sN.controller.solver) + " in the loop)");
    report.horizons.push_back(sim::visit_model(sN.controller.model, [&](auto nx) {
      return bench_horizon<nx()>(sN, N, o, settings, say);
    }));
  }
  say("whole scenario end to end with each backend");
  report.end_to_end.push_back(end_to_end(s, SolverKind::kIpopt, o.ipopt_end_to_end_repeats));
  report.end_to_end.push_back(end_to_end(s, SolverKind::kRiccati, o.end_to_end_repeats));
  return report;
}

namespace {

double ratio(double a, double b) { return b > 0.0 ? a / b : 0.0; }

/// The solver's tail at one horizon: iterations, cold starts, what did not solve, the QPs by
/// event and the slowest ones, and the whole closed loop's steps.
std::string tail_text(const HorizonBench& h, int slowest) {
  std::string out;
  const auto its = [](const IterationStats& s) {
    return "median " + fmt("%.0f", s.median) + ", p95 " + fmt("%.1f", s.p95) + ", max " + std::to_string(s.max);
  };
  out += "  riccati warm-started as in the loop: iterations " + its(h.iterations_riccati) + "; time p95/median " +
         fmt("%.1f", ratio(h.riccati.p95_us, h.riccati.median_us)) + "x, max/median " +
         fmt("%.1f", ratio(h.riccati.max_us, h.riccati.median_us)) + "x\n";
  if (h.cold) {
    out += "  riccati from a cold start: solved " + std::to_string(h.solved_riccati_cold) + " of " +
           std::to_string(h.qps) + "; iterations " + its(h.iterations_riccati_cold) + "; time median " +
           fmt("%.1f", h.riccati_cold.median_us) + " us, p95 " + fmt("%.1f", h.riccati_cold.p95_us) + " us, max " +
           fmt("%.1f", h.riccati_cold.max_us) + " us\n";
  }
  const auto unsolved = [&](bool cold) {
    std::string list;
    for (const auto& q : h.per_qp) {
      const std::string& st = cold ? q.cold_status : q.warm_status;
      if (st == "solved") continue;
      list += (list.empty() ? "" : ", ") + std::string("step ") + std::to_string(q.step) + " " + st;
    }
    return list.empty() ? std::string("none") : list;
  };
  out += "  not solved (iteration limit, numerical error, infeasible): warm " + unsolved(false);
  if (h.cold) out += "; cold " + unsolved(true);
  out += "\n";
  // By event, in a fixed order.
  out += "  by event (warm)       QPs  median it  max it  median us     max us\n";
  for (const char* ev : {"first step", "stage 1", "stage switch", "stage 2", "terminal set relaxed", "no warm start"}) {
    std::vector<double> it, us;
    for (const auto& q : h.per_qp) {
      if (q.event != ev) continue;
      it.push_back(q.warm_iterations);
      us.push_back(q.warm_us);
    }
    if (it.empty()) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, "    %-20s %4zu %10.0f %7.0f %10.1f %10.1f\n", ev, it.size(), median(it),
                  *std::max_element(it.begin(), it.end()), median(us), *std::max_element(us.begin(), us.end()));
    out += buf;
  }
  std::vector<const QpTiming*> slow;
  for (const auto& q : h.per_qp) slow.push_back(&q);
  std::sort(slow.begin(), slow.end(), [](const QpTiming* a, const QpTiming* b) { return a->warm_us > b->warm_us; });
  if (!slow.empty()) out += "  slowest (warm):\n";
  for (std::size_t i = 0; i < slow.size() && static_cast<int>(i) < slowest; ++i) {
    const QpTiming& q = *slow[i];
    out += "    step " + std::to_string(q.step) + " (" + q.event + "): " + std::to_string(q.warm_iterations) + " it, " +
           fmt("%.1f", q.warm_us) + " us (" + fmt("%.1f", q.warm_us / std::max(1, q.warm_iterations + 1)) +
           " us per factorisation), active-set changes " +
           (q.active_set_changes < 0 ? std::string("-") : std::to_string(q.active_set_changes)) +
           (h.cold ? ", cold " + std::to_string(q.cold_iterations) + " it" : std::string()) + "\n";
  }
  const ClosedLoopTail& l = h.loop;
  out += "  closed loop, second run (" + std::to_string(l.steps) + " solves): median " + fmt("%.3f", l.median_ms) +
         " ms, p95 " + fmt("%.3f", l.p95_ms) + " ms (" + fmt("%.1f", ratio(l.p95_ms, l.median_ms)) + "x), max " +
         fmt("%.3f", l.max_ms) + " ms at step " + std::to_string(l.worst_step) + " (" +
         fmt("%.1f", ratio(l.max_ms, l.median_ms)) + "x); first step " + fmt("%.3f", l.first_step_ms) + " ms (" +
         fmt("%.1f", ratio(l.first_step_ms, l.median_ms)) + "x); iteration limit " + std::to_string(l.iteration_limit) +
         ", failed solves " + std::to_string(l.failed_solves) + ", fallbacks " + std::to_string(l.fallbacks) +
         ", terminal relaxed " + std::to_string(l.terminal_relaxed) + "\n";
  return out;
}

}  // namespace

std::string bench_text(const BenchReport& r) {
  std::string out = "quadmpc bench: " + r.scenario +
                    " (times per QP in microseconds: the median over repeats of one QP, then the "
                    "median and p95 over the recorded QPs)\n";
  for (const auto& h : r.horizons) {
    out += "N = " + std::to_string(h.horizon) + ": " + std::to_string(h.qps) +
           " recorded QPs, solved ipopt " + std::to_string(h.solved_ipopt) + ", riccati " +
           std::to_string(h.solved_riccati) + "; u0 agrees to 1e-5 on " +
           std::to_string(h.u0_agree) + " (largest relative difference " +
           fmt("%.1e", h.max_u0_difference) + ")\n";
    const auto line = [&](const char* name, const TimingStats& t, double iterations) {
      out += std::string("  ") + name + fmt("%12.1f", t.median_us) + fmt("%12.1f", t.p95_us) +
             fmt("%12.1f", t.mean_us) + fmt("%12.1f", t.max_us) +
             (iterations >= 0 ? fmt("%10.2f", iterations) : std::string("         -")) + "\n";
    };
    out += "  backend        median         p95        mean         max  mean iter\n";
    line("ipopt   ", h.ipopt, h.mean_iterations_ipopt);
    line("riccati ", h.riccati, h.mean_iterations_riccati);
    line("floor   ", h.floor, -1.0);
    out += "  ratio ipopt/riccati: median " + fmt("%.1f", h.ipopt.median_us / h.riccati.median_us) +
           "x, p95 " + fmt("%.1f", h.ipopt.p95_us / h.riccati.p95_us) +
           "x; riccati/floor: median " + fmt("%.1f", h.riccati.median_us / h.floor.median_us) +
           ", p95 " + fmt("%.1f", h.riccati.p95_us / h.floor.p95_us) + "\n";
    out += "  per-QP ratio ipopt/riccati (each QP timed back to back): median " +
           fmt("%.1f", h.ratio_per_qp_median) + "x, p5 " + fmt("%.1f", h.ratio_per_qp_p5) +
           "x, least " + fmt("%.1f", h.ratio_per_qp_min) + "x\n";
    out += tail_text(h, r.slowest);
  }
  out += "whole scenario (controller design + closed loop, median of runs):\n";
  for (const auto& e : r.end_to_end) {
    out += "  " + e.backend + ": " + fmt("%.4f", e.wall_s) + " s (loop " + fmt("%.4f", e.loop_s) +
           " s; median of " + std::to_string(e.runs) + " runs), " + std::to_string(e.steps) + " steps, goal " +
           (e.reached_goal ? "yes" : "no") + ", collisions " + std::to_string(e.collisions) +
           ", final error " + fmt("%.2e", e.final_position_error) + " m\n";
  }
  if (r.end_to_end.size() == 2 && r.end_to_end[1].wall_s > 0.0) {
    out += "  ratio ipopt/riccati: " + fmt("%.1f", r.end_to_end[0].wall_s / r.end_to_end[1].wall_s) +
           "x (loop only " + fmt("%.1f", r.end_to_end[0].loop_s / r.end_to_end[1].loop_s) + "x)\n";
  }
  return out;
}

nlohmann::json bench_json(const BenchReport& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  const auto timing = [](const TimingStats& t) {
    return nlohmann::json{{"median_us", t.median_us}, {"p95_us", t.p95_us}, {"mean_us", t.mean_us},
                          {"max_us", t.max_us}};
  };
  j["horizons"] = nlohmann::json::array();
  for (const auto& h : r.horizons) {
    j["horizons"].push_back({{"horizon", h.horizon},
                             {"qps", h.qps},
                             {"ipopt", timing(h.ipopt)},
                             {"riccati", timing(h.riccati)},
                             {"floor", timing(h.floor)},
                             {"mean_iterations_ipopt", h.mean_iterations_ipopt},
                             {"mean_iterations_riccati", h.mean_iterations_riccati},
                             {"solved_ipopt", h.solved_ipopt},
                             {"solved_riccati", h.solved_riccati},
                             {"u0_agree", h.u0_agree},
                             {"max_u0_difference", h.max_u0_difference},
                             {"ratio_ipopt_riccati_median", h.ipopt.median_us / h.riccati.median_us},
                             {"ratio_riccati_floor_median", h.riccati.median_us / h.floor.median_us},
                             {"ratio_per_qp_median", h.ratio_per_qp_median},
                             {"ratio_per_qp_p5", h.ratio_per_qp_p5},
                             {"ratio_per_qp_min", h.ratio_per_qp_min}});
    nlohmann::json& jh = j["horizons"].back();
    const auto its = [](const IterationStats& s) {
      return nlohmann::json{{"median", s.median}, {"p95", s.p95}, {"max", s.max}};
    };
    jh["iterations_riccati"] = its(h.iterations_riccati);
    if (h.cold) {
      jh["riccati_cold"] = timing(h.riccati_cold);
      jh["iterations_riccati_cold"] = its(h.iterations_riccati_cold);
      jh["solved_riccati_cold"] = h.solved_riccati_cold;
    }
    jh["per_qp"] = nlohmann::json::array();
    for (const auto& q : h.per_qp) {
      nlohmann::json jq{{"step", q.step},
                        {"stage", q.stage},
                        {"event", q.event},
                        {"active_set_changes", q.active_set_changes},
                        {"warm_us", q.warm_us},
                        {"warm_iterations", q.warm_iterations},
                        {"warm_status", q.warm_status}};
      if (h.cold) {
        jq["cold_us"] = q.cold_us;
        jq["cold_iterations"] = q.cold_iterations;
        jq["cold_status"] = q.cold_status;
      }
      jh["per_qp"].push_back(std::move(jq));
    }
    const ClosedLoopTail& l = h.loop;
    jh["closed_loop"] = {{"steps", l.steps},
                         {"median_ms", l.median_ms},
                         {"p95_ms", l.p95_ms},
                         {"max_ms", l.max_ms},
                         {"worst_step", l.worst_step},
                         {"first_step_ms", l.first_step_ms},
                         {"iteration_limit", l.iteration_limit},
                         {"failed_solves", l.failed_solves},
                         {"fallbacks", l.fallbacks},
                         {"terminal_relaxed", l.terminal_relaxed}};
  }
  j["end_to_end"] = nlohmann::json::array();
  for (const auto& e : r.end_to_end) {
    j["end_to_end"].push_back({{"backend", e.backend},
                               {"runs", e.runs},
                               {"wall_s", e.wall_s},
                               {"loop_s", e.loop_s},
                               {"steps", e.steps},
                               {"reached_goal", e.reached_goal},
                               {"collisions", e.collisions},
                               {"final_position_error", e.final_position_error}});
  }
  return j;
}

}  // namespace quadmpc::app
