#include "quadmpc/sim/flight_log.hpp"

#include <algorithm>
#include <cmath>

#include "quadmpc/common/statistics.hpp"
#include "quadmpc/io/files.hpp"
#include "quadmpc/model/linear_model.hpp"

namespace quadmpc::sim {

namespace {

/// Convergence threshold of the wind estimate when the wind is zero (10 % of nothing) [m/s^2].
constexpr double kDisturbanceFloor = 0.01;
/// The window of the hover figures: the last 5 s of the flight [s].
constexpr double kTailWindow = 5.0;

const char* const kStateNames[kPlantStates] = {"x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r"};
const char* const kModelNames[kStates] = {"x", "y", "z", "vx", "vy", "vz", "phi", "theta", "phidot", "thetadot"};

std::vector<std::string> make_columns() {
  std::vector<std::string> c{"t"};
  for (const char* n : kStateNames) c.emplace_back(n);
  for (const char* n : kModelNames) c.emplace_back(std::string("est_") + n);
  for (const char* n : kModelNames) c.emplace_back(std::string("meas_") + n);
  for (const char* n : {"d_x", "d_y", "d_z", "dhat_x", "dhat_y", "dhat_z", "F1", "F2", "F3", "F4",
                        "stage", "goal_x", "goal_y", "goal_z"})
    c.emplace_back(n);
  for (const char* n : kModelNames) c.emplace_back(std::string("ref_") + n);
  for (const char* n : {"target_exact", "clearance", "halfplanes", "solver_status", "solver_iterations",
                        "solve_time_ms", "kkt_residual", "input_source", "terminal_relaxed",
                        "soft_violation", "terminal_level"})
    c.emplace_back(n);
  return c;
}

}  // namespace

const std::vector<std::string>& log_columns() {
  static const std::vector<std::string> columns = make_columns();
  return columns;
}

const std::vector<std::string>& wall_clock_columns() {
  static const std::vector<std::string> columns{"solve_time_ms"};
  return columns;
}

void append_csv_header(std::string& out) {
  const auto& c = log_columns();
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i) out += ',';
    out += c[i];
  }
  out += '\n';
}

void append_csv_row(std::string& out, const LogRow& r) {
  auto num = [&out](double v) { out += ','; io::append_double(out, v); };
  auto text = [&out](std::string_view v) { out += ','; out += v; };
  io::append_double(out, r.t);
  for (int i = 0; i < kPlantStates; ++i) num(r.x_true(i));
  for (int i = 0; i < kStates; ++i) num(r.x_hat(i));
  for (int i = 0; i < kStates; ++i) num(r.y(i));
  for (int i = 0; i < 3; ++i) num(r.d_true(i));
  for (int i = 0; i < 3; ++i) num(r.d_hat(i));
  for (int i = 0; i < kInputs; ++i) num(r.F(i));
  num(r.stage);
  for (int i = 0; i < 3; ++i) num(r.goal(i));
  for (int i = 0; i < kStates; ++i) num(r.x_ref(i));
  num(r.target_exact ? 1 : 0);
  num(r.clearance);
  num(r.halfplanes);
  // One column: an invalid problem reads "invalid_problem" there as it did as a status.
  text(!r.solved_qp ? std::string_view("none")
       : r.solver_error != solvers::SolveError::kNone ? solvers::to_string(r.solver_error)
                                                      : solvers::to_string(r.solver_status));
  num(r.solver_iterations);
  num(r.solve_time_ms);
  num(r.kkt_residual);
  text(mpc::to_string(r.input_source));
  num(r.terminal_relaxed ? 1 : 0);
  num(r.soft_violation);
  num(r.terminal_level);
  out += '\n';
}

std::string halfplanes_csv(const RunResult& r) {
  std::string out = "t,id,normal_x,normal_y,offset\n";
  out.reserve(r.halfplanes.size() * 80 + out.size());
  for (const LoggedHalfplane& h : r.halfplanes) {
    io::append_double(out, r.log[static_cast<std::size_t>(h.step)].t);
    out += ',';
    out += std::to_string(h.obstacle);
    for (double v : {h.normal.x(), h.normal.y(), h.offset}) {
      out += ',';
      io::append_double(out, v);
    }
    out += '\n';
  }
  return out;
}

std::string obstacles_csv(const Scenario& s, const RunResult& r) {
  std::string out = "t,id,x,y,radius\n";
  out.reserve(r.log.size() * s.obstacles.size() * 60 + out.size());
  for (const LogRow& row : r.log) {
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      const Cylinder c = s.obstacles[i].at(row.t);
      io::append_double(out, row.t);
      out += ',';
      out += std::to_string(i);
      for (double v : {c.cx, c.cy, c.radius}) {
        out += ',';
        io::append_double(out, v);
      }
      out += '\n';
    }
  }
  return out;
}

std::string log_csv(const RunResult& r) {
  std::string out;
  out.reserve(r.log.size() * 1200 + 2000);
  append_csv_header(out);
  for (const auto& row : r.log) append_csv_row(out, row);
  return out;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

template <class T>
nlohmann::json optional_json(const std::optional<T>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json summary_json(const Summary& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["seed"] = s.seed;
  j["reached_goal"] = s.reached_goal;
  j["time_to_goal"] = optional_json(s.time_to_goal);
  j["steps_to_goal"] = s.steps_to_goal >= 0 ? nlohmann::json(s.steps_to_goal) : nlohmann::json(nullptr);
  j["final_position_error"] = s.final_position_error;
  j["steady_state_error"] = s.steady_state_error;
  j["tracking_cost"] = s.tracking_cost;
  j["min_clearance"] = number_or_null(s.min_clearance);
  j["collisions"] = s.collisions;
  j["max_tilt"] = s.max_tilt;
  j["max_yaw"] = s.max_yaw;
  j["solver_failures"] = s.solver_failures;
  j["fallbacks"] = s.fallbacks;
  j["terminal_relaxed_steps"] = s.terminal_relaxed_steps;
  j["injected_faults"] = s.injected_faults;
  j["soft_violation_steps"] = s.soft_violation_steps;
  j["solve_time_ms"] = {{"mean", s.solve_time_ms.mean}, {"p50", s.solve_time_ms.p50},
                        {"p95", s.solve_time_ms.p95}, {"max", s.solve_time_ms.max}};
  j["wall_time_s"] = s.wall_time_s;
  j["steps"] = s.steps;
  j["stage2_start_time"] = optional_json(s.stage2_start_time);
  j["disturbance_estimate_error"] = s.disturbance_estimate_error;
  j["disturbance_converged_time"] = optional_json(s.disturbance_converged_time);
  j["state_estimate_rmse"] = s.state_estimate_rmse;
  j["position_estimate_rmse"] = s.position_estimate_rmse;
  j["tail_window_s"] = s.tail_window_s;
  j["hover_position_error_rms"] = s.hover_position_error_rms;
  j["wind_estimate_error_rms"] = s.wind_estimate_error_rms;
  j["terminal_c_max"] = number_or_null(s.terminal_c_max);
  j["terminal_binding"] = s.terminal_binding;
  j["units"] = {{"time", "s"}, {"distance", "m"}, {"angle", "rad"}, {"disturbance", "m/s^2"},
                {"solve_time_ms", "ms"}};
  return j;
}

FlightRecorder::FlightRecorder(const Scenario& s, int steps)
    : goal_W_(s.goal_position), goal_tolerance_(s.goal_tolerance), dt_(s.controller.dt) {
  result_.log.reserve(static_cast<std::size_t>(steps));
  result_.halfplanes.reserve(static_cast<std::size_t>(steps) * s.obstacles.size());
  solve_times_.reserve(static_cast<std::size_t>(steps));
  Summary& sum = result_.summary;
  sum.name = s.name;
  sum.seed = s.seed;
  sum.min_clearance = std::numeric_limits<double>::infinity();
}

void FlightRecorder::record_halfplanes(const obstacles::FreeRegion& region) {
  const int step = static_cast<int>(result_.log.size()) - 1;
  for (const obstacles::Halfplane& h : region) result_.halfplanes.push_back({step, h.obstacle, h.normal, h.offset});
}

void FlightRecorder::record(const LogRow& row, const StepFacts& facts) {
  Summary& sum = result_.summary;
  const PlantState& x = row.x_true;
  const int k = static_cast<int>(result_.log.size());
  if (facts.switched) sum.stage2_start_time = row.t;
  if (facts.terminal_c_max && sum.terminal_binding.empty()) {
    sum.terminal_c_max = *facts.terminal_c_max;
    if (facts.terminal_binding) sum.terminal_binding = *facts.terminal_binding;
  }
  sum.min_clearance = std::min(sum.min_clearance, row.clearance);
  if (row.clearance < 0.0) ++sum.collisions;
  sum.max_tilt = std::max({sum.max_tilt, std::abs(x(plant_index::kPhi)), std::abs(x(plant_index::kTheta))});
  sum.max_yaw = std::max(sum.max_yaw, std::abs(x(plant_index::kPsi)));
  sum.solver_failures += facts.failed_solves;
  if (facts.fallback) ++sum.fallbacks;
  if (row.terminal_relaxed) ++sum.terminal_relaxed_steps;
  if (row.soft_violation > 1e-6) ++sum.soft_violation_steps;
  solve_times_.push_back(row.solve_time_ms);
  const double pos_err = (x.head<3>() - goal_W_).norm();
  sum.tracking_cost += dt_ * pos_err * pos_err;
  if (!sum.reached_goal && pos_err < goal_tolerance_) {
    sum.reached_goal = true;
    sum.time_to_goal = row.t;
    sum.steps_to_goal = k;
  }
  const StateVector e = row.x_hat - model::plant_to_model(x);
  est_sq_ += e.squaredNorm();
  pos_sq_ += e.head<3>().squaredNorm();
  const double d_err = (row.d_hat - row.d_true).norm();
  if (d_err <= std::max(0.1 * row.d_true.norm(), kDisturbanceFloor)) {
    if (!sum.disturbance_converged_time) sum.disturbance_converged_time = row.t;
  } else {
    sum.disturbance_converged_time.reset();
  }
  result_.log.push_back(row);
}

RunResult FlightRecorder::finish(const PlantState& x_final, int injected_faults, double wall_time_s) {
  Summary& sum = result_.summary;
  const auto& log = result_.log;
  const int steps = static_cast<int>(log.size());
  sum.steps = steps;
  sum.injected_faults = injected_faults;
  sum.final_position_error = (x_final.head<3>() - goal_W_).norm();
  const int tail = std::min(steps, static_cast<int>(std::lround(2.0 / dt_)));
  for (int k = steps - tail; k < steps; ++k)
    sum.steady_state_error =
        std::max(sum.steady_state_error, (log[static_cast<std::size_t>(k)].x_true.head<3>() - goal_W_).norm());
  // The hover figures over the last kTailWindow seconds of the flight (all of it if shorter).
  const int window = std::min(steps, static_cast<int>(std::lround(kTailWindow / dt_)));
  double pos_sq = 0.0, wind_sq = 0.0;
  for (int k = steps - window; k < steps; ++k) {
    const LogRow& row = log[static_cast<std::size_t>(k)];
    pos_sq += (row.x_true.head<3>() - goal_W_).squaredNorm();
    wind_sq += (row.d_hat - row.d_true).squaredNorm();
  }
  sum.tail_window_s = window * dt_;
  if (window > 0) {
    sum.hover_position_error_rms = std::sqrt(pos_sq / window);
    sum.wind_estimate_error_rms = std::sqrt(wind_sq / window);
  }
  if (steps > 0) {
    sum.disturbance_estimate_error = (log.back().d_hat - log.back().d_true).norm();
    sum.state_estimate_rmse = std::sqrt(est_sq_ / steps);
    sum.position_estimate_rmse = std::sqrt(pos_sq_ / steps);
  }
  if (!solve_times_.empty()) {
    double total = 0.0;
    for (double v : solve_times_) total += v;
    sum.solve_time_ms.mean = total / static_cast<double>(solve_times_.size());
    sum.solve_time_ms.p50 = percentile(solve_times_, 0.5);
    sum.solve_time_ms.p95 = percentile(solve_times_, 0.95);
    sum.solve_time_ms.max = *std::max_element(solve_times_.begin(), solve_times_.end());
  }
  sum.wall_time_s = wall_time_s;
  return std::move(result_);
}

}  // namespace quadmpc::sim
