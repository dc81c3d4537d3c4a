#pragma once
// What a flight leaves behind: one log.csv row per control step and the summary, accumulated in
// one place (FlightRecorder) and written in one place (log_csv, summary_json).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadmpc/common/types.hpp"
#include "quadmpc/mpc/controller.hpp"
#include "quadmpc/obstacles/free_region.hpp"
#include "quadmpc/scenario/scenario.hpp"

namespace quadmpc::sim {

/// One row of log.csv: the state of the loop at time t, and the input applied over [t, t + dt).
struct LogRow {
  double t = 0.0;                     ///< [s]
  PlantState x_true = PlantState::Zero();
  StateVector x_hat = StateVector::Zero();
  StateVector y = StateVector::Zero();  ///< measurement
  Vector3 d_true = Vector3::Zero();     ///< wind [m/s^2]
  Vector3 d_hat = Vector3::Zero();
  InputVector F = InputVector::Zero();  ///< rotor forces applied [N]
  int stage = 1;
  Vector3 goal = Vector3::Zero();       ///< current (intermediate or final) goal [m]
  StateVector x_ref = StateVector::Zero();  ///< selected target state
  bool target_exact = true;
  double clearance = 0.0;               ///< true distance to the nearest obstacle surface
                                        ///< inflated by the vehicle radius [m]
  int halfplanes = 0;
  solvers::SolveStatus solver_status = solvers::SolveStatus::kSolved;
  solvers::SolveError solver_error = solvers::SolveError::kNone;  ///< logged as the status if set
  bool solved_qp = true;                ///< false: no QP this step, status logged as "none"
  int solver_iterations = 0;
  double solve_time_ms = 0.0;           ///< wall clock
  double kkt_residual = 0.0;
  mpc::InputSource input_source = mpc::InputSource::kOptimal;
  bool terminal_relaxed = false;
  double soft_violation = 0.0;          ///< largest planned halfplane slack [m]
  double terminal_level = 0.0;          ///< c in force (stage 2) [-]
  /// Wall clock of the controller's whole step [ms]: building the QP, the nonlinear MPC's
  /// linearisation, every solve, the fallbacks. Not in log.csv (`quadmpc bench --controller nmpc`).
  double controller_time_ms = 0.0;
};

/// Column names of log.csv, in order.
const std::vector<std::string>& log_columns();
/// Columns that depend on the wall clock (excluded from determinism and regression checks).
const std::vector<std::string>& wall_clock_columns();
void append_csv_header(std::string& out);
void append_csv_row(std::string& out, const LogRow& row);

struct SolveTimeStats { double mean = 0, p50 = 0, p95 = 0, max = 0; };  ///< [ms]

struct Summary {
  std::string name;
  std::uint64_t seed = 0;
  bool reached_goal = false;
  std::optional<double> time_to_goal;   ///< [s]
  int steps_to_goal = -1;
  double final_position_error = 0.0;    ///< [m]
  double steady_state_error = 0.0;      ///< max |p - goal| over the last 2 s [m]
  double tracking_cost = 0.0;           ///< sum over steps of dt |p - goal|^2: the integral of the squared distance to the goal [m^2 s]
  double min_clearance = 0.0;           ///< [m]
  int collisions = 0;                   ///< steps with negative clearance
  double max_tilt = 0.0;                ///< max |phi|, |theta| [rad]
  double max_yaw = 0.0;                 ///< max |psi| [rad]
  int solver_failures = 0;              ///< solves not usable: status other than solved, or a
                                        ///< "solved" answer that was non-finite or misshapen
  int fallbacks = 0;                    ///< steps whose input did not come from a solve
  int terminal_relaxed_steps = 0;
  int injected_faults = 0;              ///< solves corrupted by controller.fault_injection
  int soft_violation_steps = 0;         ///< steps whose plan used a halfplane slack > 1e-6 m
  SolveTimeStats solve_time_ms;
  double wall_time_s = 0.0;
  int steps = 0;
  std::optional<double> stage2_start_time;  ///< [s]
  double disturbance_estimate_error = 0.0;  ///< final |dhat - d| [m/s^2]
  std::optional<double> disturbance_converged_time;  ///< first t after which |dhat - d| stays <= max(10 % |d|, 0.01 m/s^2) [s]
  double state_estimate_rmse = 0.0;     ///< RMS over steps of |x_hat - x| (10 model states)
  double position_estimate_rmse = 0.0;  ///< [m]
  double tail_window_s = 0.0;           ///< the window of the two figures below: the last 5 s (or the flight)
  double hover_position_error_rms = 0.0;  ///< RMS of |p - goal| over the tail window [m]
  double wind_estimate_error_rms = 0.0;   ///< RMS of |dhat - d| over the tail window [m/s^2]
  double terminal_c_max = 0.0;          ///< at the stage-2 switch (frozen constraints)
  std::string terminal_binding;
};

/// Wall time of one flight's closed loop by part [s], summed over the steps (`quadmpc profile`).
/// Wall clock: never in summary.json or the logs, which stay the same run after run.
struct LoopProfile {
  double setup = 0.0;       ///< the components built before the first step (solver workspace, observer, planner, ...)
  double wind = 0.0;        ///< the disturbance of each step
  double observer = 0.0;    ///< noisy measurement and the estimator's update
  double planner = 0.0;     ///< halfplanes, stage and intermediate goal; the terminal level in stage 2
  double target = 0.0;      ///< the target selector
  double solver = 0.0;      ///< inside the QP solves (the solve_time_ms the log reports)
  double controller = 0.0;  ///< the controller's own work around the solves (building the QP, the warm start, fallbacks)
  double plant = 0.0;       ///< the rotors and the RK4 integration of the nonlinear plant
  double logging = 0.0;     ///< the log row, clearance, the step callback and the recorder
  double summary = 0.0;     ///< the summary after the last step
};

/// One halfplane n' p >= offset [m] the QP got for its first predicted stage at a step
/// (halfplanes.csv): the controller's own, randomly tilted view of one obstacle.
struct LoggedHalfplane {
  int step = 0;       ///< row of log.csv
  int obstacle = -1;  ///< index in the scenario's obstacles
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0.0;  ///< [m]
};

struct RunResult {
  std::vector<LogRow> log;
  std::vector<LoggedHalfplane> halfplanes;  ///< every step's, in step order
  Summary summary;
  LoopProfile profile;
};

/// log.csv text of a run (header and one row per step).
std::string log_csv(const RunResult& r);

/// halfplanes.csv text of a run: t [s], id, normal_x, normal_y, offset [m], one row per halfplane
/// of each step's first predicted stage.
std::string halfplanes_csv(const RunResult& r);

/// obstacles.csv text of a run: t [s], id, x, y, radius [m], every obstacle's centre at each
/// step's time (the scenario's obstacles, Cylinder::at).
std::string obstacles_csv(const Scenario& s, const RunResult& r);

/// A finite number as itself, anything else as JSON null (summary.json, analyze --json).
nlohmann::json number_or_null(double v);

/// summary.json of a run (units in its "units" entry).
nlohmann::json summary_json(const Summary& s);

/// What a step contributes to the summary beyond its log row.
struct StepFacts {
  int failed_solves = 0;      ///< unusable solves this step
  bool fallback = false;      ///< the input did not come from the controller's own law
  bool switched = false;      ///< stage 2 began at this step
  std::optional<double> terminal_c_max;  ///< stage 2: c_max about this step's target
  const std::string* terminal_binding = nullptr;  ///< the constraint that sets it (null: none)
};

/// Accumulates the log and the summary of one flight, step by step (storage reserved up front).
class FlightRecorder {
 public:
  FlightRecorder(const Scenario& s, int steps);
  void record(const LogRow& row, const StepFacts& facts);
  /// The halfplanes of the step just recorded (its first predicted stage).
  void record_halfplanes(const obstacles::FreeRegion& region);
  /// The finished run: `x_final` is the plant state after the last period, `injected_faults` the
  /// solves corrupted on purpose, `wall_time_s` the flight's wall-clock time [s].
  RunResult finish(const PlantState& x_final, int injected_faults, double wall_time_s);

 private:
  Vector3 goal_W_;
  double goal_tolerance_;
  double dt_;
  RunResult result_;
  std::vector<double> solve_times_;  ///< [ms]
  double est_sq_ = 0.0, pos_sq_ = 0.0;
};

}  // namespace quadmpc::sim
