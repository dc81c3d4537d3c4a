#include "quadmpc/sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "quadmpc/common/random.hpp"
#include "quadmpc/design/terminal_set.hpp"
#include "quadmpc/io/files.hpp"
#include "quadmpc/observer/luenberger.hpp"
#include "quadmpc/obstacles/convexify.hpp"
#include "quadmpc/obstacles/projection.hpp"
#include "quadmpc/solvers/fault_injection.hpp"
#include "quadmpc/target/target_selector.hpp"

namespace quadmpc::sim {

namespace {

constexpr std::uint64_t kNoiseStream = 1;
constexpr std::uint64_t kTiltStream = 2;
constexpr std::uint64_t kFaultStream = 3;
/// Convergence threshold of the wind estimate when the wind is zero (10 % of nothing) [m/s^2].
constexpr double kDisturbanceFloor = 0.01;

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

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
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
  text(r.solver_error != solvers::SolveError::kNone ? solvers::to_string(r.solver_error)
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

std::string log_csv(const RunResult& r) {
  std::string out;
  out.reserve(r.log.size() * 1200 + 2000);
  append_csv_header(out);
  for (const auto& row : r.log) append_csv_row(out, row);
  return out;
}

RunResult run_closed_loop(const Scenario& s, const ControllerDesign& design, const StepCallback& on_step) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto& cfg = s.controller;
  const double dt = cfg.dt;
  const int steps = static_cast<int>(std::floor(s.duration / dt + 1e-9));

  // Controller pieces.
  const mpc::MpcModel mm = mpc_model(design, cfg);
  solvers::SolverSettings settings;
  settings.max_iterations = cfg.max_iterations;
  mpc::MpcController controller(mm, cfg.solver, settings);
  const solvers::FaultInjectingSolver* faults = nullptr;
  if (cfg.fault_injection.fraction > 0.0) {
    auto wrapped = std::make_unique<solvers::FaultInjectingSolver>(
        solvers::make_solver(cfg.solver, settings), cfg.fault_injection, Random::derive(s.seed, kFaultStream));
    faults = wrapped.get();
    controller.set_solver(std::move(wrapped));
  }

  target::TargetSelector selector;
  {
    target::SteadyStateModel ssm{design.discrete.A, design.discrete.B, design.discrete.Bd};
    target::TargetBounds bounds{design.x_lb, design.x_ub, design.u_lb, design.u_ub};
    selector.configure(ssm, bounds, Eigen::MatrixXd(yaw_torque_row().transpose()));
  }

  const observer::AugmentedModel aug = observer::augment(design.discrete);
  observer::LuenbergerObserver obs(aug, design.observer.L);

  Random noise_rng(Random::derive(s.seed, kNoiseStream));
  Random tilt_rng(Random::derive(s.seed, kTiltStream));
  std::vector<double> tilts;
  tilts.reserve(s.obstacles.size());

  obstacles::FreeRegion region;
  std::vector<design::PositionHalfplane> frozen;
  frozen.reserve(s.obstacles.size());
  std::optional<design::TerminalLevelTable> terminal_table;  // for `frozen`, from the switch on
  bool stage2 = false;
  double terminal_level = 0.0;

  PlantState x = plant::hover_state(s.start_position);
  const double hover = design.params.hover_force();
  InputVector u_prev = InputVector::Zero();

  RunResult result;
  result.log.reserve(static_cast<std::size_t>(steps));
  Summary& sum = result.summary;
  sum.name = s.name;
  sum.seed = s.seed;
  sum.min_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> solve_times;
  solve_times.reserve(static_cast<std::size_t>(steps));
  double est_sq = 0.0, pos_sq = 0.0;
  const double wind_norm = s.wind_acceleration.norm();

  for (int k = 0; k < steps; ++k) {
    LogRow row;
    row.t = std::round(k * dt * 1e9) / 1e9;  // [s], printed without binary noise (0.3, not 0.30000000000000004)
    row.x_true = x;
    row.d_true = s.wind_acceleration;

    // 1. Measurement with seeded Gaussian noise.
    StateVector y = model::plant_to_model(x);
    for (int i = 0; i < kStates; ++i)
      y(i) += (i < 3 ? s.noise_position_std : s.noise_other_std) * noise_rng.normal();
    row.y = y;

    // 2. Observer: the current measurement corrects the prediction made with the last input.
    if (k == 0) obs.reset(y);
    else obs.update(u_prev, y);
    const StateVector x_hat = obs.state();
    const DisturbanceVector d_hat = obs.disturbance();
    row.x_hat = x_hat;
    row.d_hat = d_hat;

    // 3. Convexification around the estimated position, and the intermediate goal.
    const Eigen::Vector2d p_hat = x_hat.head<2>();
    const Eigen::Vector2d goal_xy = s.goal_position.head<2>();
    if (!stage2) {
      obstacles::draw_tilts(tilt_rng, cfg.random_tilt, static_cast<int>(s.obstacles.size()), tilts);
      obstacles::convexify(s.obstacles, design.inflation, p_hat, tilts, region);
      if (obstacles::contains(region, goal_xy, cfg.stage2_switch_margin)) {
        stage2 = true;  // freeze the region from now on
        sum.stage2_start_time = row.t;
      }
    }
    Vector3 goal = s.goal_position;
    if (!stage2) goal.head<2>() = obstacles::project(region, goal_xy).point;
    row.goal = goal;
    row.stage = stage2 ? 2 : 1;
    row.halfplanes = region.size();

    // 4. Target for the current goal and the estimated wind.
    const target::TargetResult tr = selector.select(goal, d_hat);
    row.x_ref = tr.x_r;
    row.target_exact = tr.exact;

    // 5. Terminal level for the frozen constraints about the current target.
    if (stage2) {
      if (frozen.empty()) {  // the frozen region's halfplanes, built once at the switch
        for (const auto& h : region) frozen.push_back({h.normal, h.offset});
        // a'P^-1 a of every row once; each step then only updates the slacks (no allocation).
        terminal_table.emplace(design.dare.P, design.dare.K, cfg.max_tilt, design.u_lb,
                               design.u_ub, frozen);
      }
      const design::TerminalLevelTable::Level tl = terminal_table->level(tr.x_r, tr.u_r);
      terminal_level = std::min(cfg.stage2_terminal_level, tl.c_max);
      if (sum.terminal_binding.empty()) {
        sum.terminal_c_max = tl.c_max;
        if (tl.binding_index >= 0) sum.terminal_binding = terminal_table->name(tl.binding_index);
      }
    }
    row.terminal_level = stage2 ? terminal_level : 0.0;

    // 6. MPC.
    mpc::MpcInput in;
    in.x_hat = x_hat;
    in.d_hat = d_hat;
    in.x_r = tr.x_r;
    in.u_r = tr.u_r;
    in.region = &region;
    in.stage2 = stage2;
    in.terminal_level = terminal_level;
    const mpc::MpcOutput out = controller.step(in);
    row.solver_status = out.result.status;
    row.solver_error = out.result.error;
    row.solver_iterations = out.result.iterations;
    row.solve_time_ms = out.result.solve_time_ms;
    row.kkt_residual = out.result.residuals.max();
    row.input_source = out.source;
    row.terminal_relaxed = out.terminal_relaxed;
    row.soft_violation = out.max_soft_violation;
    InputVector u = out.u;
    if (!u.allFinite()) u.setZero();  // the controller guarantees finiteness; never trust blindly
    // Rotor forces = hover + deviation, within [0, m g / 2] (the MPC's bounds; tilt compensation
    // can push past them, and a rotor cannot).
    double hover_k = hover;
    if (cfg.tilt_compensation) {
      const double c = std::cos(x_hat(state_index::kPhi)) * std::cos(x_hat(state_index::kTheta));
      hover_k = hover / std::max(c, 0.5);
    }
    row.F = (u + InputVector::Constant(hover_k)).cwiseMax(0.0).cwiseMin(2.0 * hover);

    // Bookkeeping.
    const Eigen::Vector2d p_true = x.head<2>();
    row.clearance = obstacles::clearance(s.obstacles, s.vehicle.radius, p_true);
    sum.min_clearance = std::min(sum.min_clearance, row.clearance);
    if (row.clearance < 0.0) ++sum.collisions;
    sum.max_tilt = std::max({sum.max_tilt, std::abs(x(plant_index::kPhi)), std::abs(x(plant_index::kTheta))});
    sum.max_yaw = std::max(sum.max_yaw, std::abs(x(plant_index::kPsi)));
    sum.solver_failures += out.failed_solves;
    if (out.source != mpc::InputSource::kOptimal) ++sum.fallbacks;
    if (out.terminal_relaxed) ++sum.terminal_relaxed_steps;
    if (out.max_soft_violation > 1e-6) ++sum.soft_violation_steps;
    solve_times.push_back(out.result.solve_time_ms);
    const double pos_err = (x.head<3>() - s.goal_position).norm();
    if (!sum.reached_goal && pos_err < s.goal_tolerance) {
      sum.reached_goal = true;
      sum.time_to_goal = row.t;
      sum.steps_to_goal = k;
    }
    const StateVector e = x_hat - model::plant_to_model(x);
    est_sq += e.squaredNorm();
    pos_sq += e.head<3>().squaredNorm();
    const double d_err = (d_hat - s.wind_acceleration).norm();
    if (d_err <= std::max(0.1 * wind_norm, kDisturbanceFloor)) {
      if (!sum.disturbance_converged_time) sum.disturbance_converged_time = row.t;
    } else {
      sum.disturbance_converged_time.reset();
    }
    if (on_step) on_step(row, controller);
    result.log.push_back(row);

    // 7. Plant: hold the rotor forces over the period.
    x = plant::simulate_period(design.params, x, row.F, s.wind_acceleration, dt, s.plant_substeps);
    u_prev = u;
  }

  sum.steps = steps;
  sum.injected_faults = faults ? faults->injected() : 0;
  sum.final_position_error = (x.head<3>() - s.goal_position).norm();
  const int tail = std::min(steps, static_cast<int>(std::lround(2.0 / dt)));
  for (int k = steps - tail; k < steps; ++k)
    sum.steady_state_error = std::max(sum.steady_state_error,
                                      (result.log[static_cast<std::size_t>(k)].x_true.head<3>() - s.goal_position).norm());
  if (steps > 0) {
    sum.disturbance_estimate_error = (result.log.back().d_hat - s.wind_acceleration).norm();
    sum.state_estimate_rmse = std::sqrt(est_sq / steps);
    sum.position_estimate_rmse = std::sqrt(pos_sq / steps);
  }
  if (!solve_times.empty()) {
    double total = 0.0;
    for (double v : solve_times) total += v;
    sum.solve_time_ms.mean = total / static_cast<double>(solve_times.size());
    sum.solve_time_ms.p50 = percentile(solve_times, 0.5);
    sum.solve_time_ms.p95 = percentile(solve_times, 0.95);
    sum.solve_time_ms.max = *std::max_element(solve_times.begin(), solve_times.end());
  }
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace quadmpc::sim
