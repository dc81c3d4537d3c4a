#pragma once
// `quadmpc bench` (issue "Speed"): the QP backends timed on the same QPs recorded from closed-loop
// runs, against the floor (one unconstrained Riccati solve of the same size), plus the whole
// scenario end to end with each backend. A benchmark that prints figures, never a pass/fail test.
// Nothing here prints.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadmpc/ocp/ocp_qp.hpp"
#include "quadmpc/scenario/scenario.hpp"

namespace quadmpc::app {

struct BenchOptions {
  std::vector<int> horizons{10, 30};  ///< both stage horizons set to each N in turn
  int qps = 100;                      ///< recorded QPs per horizon (evenly spread over the run)
  int repeats = 20;                   ///< timed solves per QP, riccati and floor (median kept)
  int ipopt_repeats = 3;              ///< timed solves per QP, Ipopt (median kept)
  /// Whole-scenario runs (median kept), riccati and Ipopt: a riccati run takes tens of
  /// milliseconds, where a pause of the machine moves one of three runs far from the others.
  int end_to_end_repeats = 15;
  int ipopt_end_to_end_repeats = 3;
  /// Also solve every recorded QP from a cold start (no warm start), riccati (`--cold`).
  bool cold = false;
  /// The slowest recorded QPs listed per horizon in the text (all of them are in the JSON).
  int slowest = 5;
};

struct TimingStats {
  double median_us = 0.0, p95_us = 0.0, mean_us = 0.0, max_us = 0.0;  ///< over the QPs [us]
};

/// Median, p95 and largest iteration count over the recorded QPs.
struct IterationStats {
  double median = 0.0, p95 = 0.0;
  int max = 0;
};

/// One recorded QP as the riccati backend met it: warm-started as in the loop, and (--cold) from
/// a cold start. event says what the loop was doing at that step (bench.cpp, qp_event).
struct QpTiming {
  int step = 0, stage = 1;
  std::string event;
  /// Inequalities (bounds, rows, the terminal set) whose activity differs between the warm start
  /// and the solution (multiplier above 1e-6 in one and not in the other); -1 without a warm start.
  int active_set_changes = -1;
  double warm_us = 0.0;
  int warm_iterations = 0;
  std::string warm_status;
  double cold_us = 0.0;  ///< 0 without --cold
  int cold_iterations = 0;
  std::string cold_status;
};

/// The solver's share of every step of one whole closed-loop run at a horizon, timed on a run
/// after a warm-up run in the same process (so first-touch memory is not counted).
struct ClosedLoopTail {
  int steps = 0;
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;  ///< solve time per step [ms]
  int worst_step = 0;
  double first_step_ms = 0.0;  ///< step 0 (a cold start) [ms]
  int iteration_limit = 0;     ///< solves that stopped at max_iterations or without progress
  int failed_solves = 0, fallbacks = 0, terminal_relaxed = 0;
};

struct HorizonBench {
  int horizon = 0;
  int qps = 0;
  TimingStats ipopt, riccati, floor;
  double mean_iterations_ipopt = 0.0, mean_iterations_riccati = 0.0;
  int solved_ipopt = 0, solved_riccati = 0;  ///< status solved
  int u0_agree = 0;              ///< QPs both solved with |u0_r - u0_i| <= 1e-5 max(1, |u0_i|)
  double max_u0_difference = 0.0;  ///< the largest such relative difference (both solved)
  /// Per QP, Ipopt's time over riccati's (the two timed back to back on the same QP, so a
  /// change of the machine's speed during the bench moves both): median, 5th percentile, least.
  double ratio_per_qp_median = 0.0, ratio_per_qp_p5 = 0.0, ratio_per_qp_min = 0.0;
  IterationStats iterations_riccati;  ///< warm-started as in the loop
  bool cold = false;                  ///< the cold fields below were measured
  TimingStats riccati_cold;
  IterationStats iterations_riccati_cold;
  int solved_riccati_cold = 0;
  std::vector<QpTiming> per_qp;       ///< in step order
  ClosedLoopTail loop;
};

struct EndToEnd {
  std::string backend;
  int runs = 0;             ///< whole-scenario runs timed
  double wall_s = 0.0;      ///< median over the runs: controller design + closed loop [s]
  double loop_s = 0.0;      ///< median closed loop only (summary wall_time_s) [s]
  int steps = 0;
  bool reached_goal = false;
  int collisions = 0;
  double final_position_error = 0.0;  ///< [m]
};

struct BenchReport {
  std::string scenario;
  std::vector<HorizonBench> horizons;
  std::vector<EndToEnd> end_to_end;  ///< ipopt, then riccati
  int slowest = 5;                    ///< BenchOptions::slowest, for the text
};

/// One unconstrained finite-horizon Riccati solve (backward pass with the affine terms, forward
/// rollout) on a QP's A, B, b, Q, q, R, r: the floor the structured backend is measured
/// against. Workspace allocated once per horizon; returns u_0. NX: the model's state count.
template <int NX>
class BasicUnconstrainedRiccati {
 public:
  QUADMPC_MODEL_TYPES(NX);
  InputVector solve(const ocp::BasicOcpQp<NX>& qp);

 private:
  std::vector<StateMatrix> P_;
  std::vector<StateVector> p_;
  std::vector<GainMatrix> K_;
  std::vector<InputVector> k_;
};
using UnconstrainedRiccati = BasicUnconstrainedRiccati<kStates>;

/// Runs the benchmark on scenario s (with the design of its controller.model). progress (may be empty) gets one line per phase.
BenchReport run_bench(const Scenario& s, const BenchOptions& options,
                      const std::function<void(const std::string&)>& progress = {});

std::string bench_text(const BenchReport& r);
nlohmann::json bench_json(const BenchReport& r);

}  // namespace quadmpc::app

namespace quadmpc::app {

/// `quadmpc bench --controller nmpc`: the nonlinear MPC (real-time iteration) beside the linear
/// MPC on the same scenario at each horizon, and the full NLP solved to convergence by Ipopt on
/// problems recorded from the RTI run. The linear MPC flies the scenario with controller.model
/// full (its tilt compensation as the scenario sets it); the nonlinear one with
/// tilt_compensation off. Each controller flies a warm-up run, then `runs` timed runs, in turn.
struct NmpcBenchOptions {
  std::vector<int> horizons{10, 30};  ///< both stage horizons set to each N in turn
  int runs = 3;                       ///< timed closed-loop runs per controller (after a warm-up)
  int nlp_problems = 20;              ///< RTI problems per horizon solved again as the full NLP
};

/// Per-step wall time of the controller's whole step (sim::LogRow::controller_time_ms) [us].
struct StepTimes {
  int steps = 0;
  double median_us = 0.0, p95_us = 0.0, max_us = 0.0;  ///< over the steps of all timed runs
  double first_step_us = 0.0;          ///< step 0 (median over the runs)
  bool reached_goal = false;
  int collisions = 0, solver_failures = 0, fallbacks = 0;
  double final_position_error = 0.0;   ///< [m] (the last timed run)
};

struct NmpcHorizonBench {
  int horizon = 0;
  StepTimes mpc, rti;
  double rti_over_mpc_median = 0.0;    ///< rti.median_us / mpc.median_us
  int nlp_problems = 0, nlp_solved = 0;
  TimingStats nlp;                     ///< Ipopt on the full NLP, started from the RTI's warm start [us]
  IterationStats nlp_iterations;
  double rti_at_nlp_steps_median_us = 0.0;  ///< the RTI's step time at the same steps [us]
  double nlp_over_rti_median = 0.0;    ///< per problem, NLP time over that step's RTI time: median
  double max_u0_difference = 0.0;      ///< largest |u0_RTI - u0_NLP| over the solved problems [N]
  std::vector<std::string> nlp_unsolved;  ///< "step k: status (detail)" of each problem Ipopt did not solve
};

struct NmpcBenchReport {
  std::string scenario;
  std::vector<NmpcHorizonBench> horizons;
};

NmpcBenchReport run_nmpc_bench(const Scenario& s, const NmpcBenchOptions& options,
                               const std::function<void(const std::string&)>& progress = {});
std::string nmpc_bench_text(const NmpcBenchReport& r);
nlohmann::json nmpc_bench_json(const NmpcBenchReport& r);

}  // namespace quadmpc::app
