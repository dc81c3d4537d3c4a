// The closed loop as the wiring of its components: the wind and the plant (the truth), the
// estimator, the obstacle planner, the target selector and the controller, each chosen by the
// scenario; the FlightRecorder keeps the log and the summary.
#include "quadmpc/sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "quadmpc/common/random.hpp"
#include "quadmpc/model/attitude_compensation.hpp"
#include "quadmpc/model/nonlinear_model.hpp"
#include "quadmpc/mpc/nmpc_controller.hpp"
#include "quadmpc/obstacles/convexify.hpp"
#include "quadmpc/observer/estimator.hpp"
#include "quadmpc/planner/obstacle_planner.hpp"
#include "quadmpc/solvers/fault_injection.hpp"
#include "quadmpc/target/target_selector.hpp"
#include "quadmpc/wind/wind.hpp"

namespace quadmpc::sim {

namespace {

// Random streams of one flight (Random::derive(seed, stream)); the forest uses stream 4.
constexpr std::uint64_t kNoiseStream = 1;
constexpr std::uint64_t kTiltStream = 2;
constexpr std::uint64_t kFaultStream = 3;
constexpr std::uint64_t kWindStream = 5;
constexpr std::uint64_t kRotorStream = 6;

/// The rotor forces [N] for the input deviation u: hover + u, within [0, max_force] (the MPC's
/// bounds; tilt compensation can push past them, and a rotor cannot).
template <int NX>
InputVector rotor_forces(const InputVector& u, double hover, double max_force, bool tilt_compensation,
                         const StateVectorN<NX>& x_hat) {
  double hover_k = hover;
  if (tilt_compensation) {
    const double c = std::cos(x_hat(state_index::kPhi)) * std::cos(x_hat(state_index::kTheta));
    hover_k = hover / std::max(c, 0.5);
  }
  return (u + InputVector::Constant(hover_k)).cwiseMax(0.0).cwiseMin(max_force);
}

/// The full model's Euler angles [rad] and its rate states [rad/s] of s.
Vector3 angles(const StateVectorN<kFullStates>& s) {
  return {s(state_index::kPhi), s(state_index::kTheta), s(state_index::kPsi)};
}
Vector3 rates(const StateVectorN<kFullStates>& s) {
  return {s(state_index::kPhiDot), s(state_index::kThetaDot), s(state_index::kR)};
}

/// Attitude compensation: the rate states of a measured full-model state, the body rates p, q,
/// r, become the Euler rates (W(eta)^-1 omega, with the measured angles).
void to_euler_rates(StateVectorN<kFullStates>& s) {
  const Vector3 eta_dot = model::euler_rates(angles(s), rates(s));
  s(state_index::kPhiDot) = eta_dot(0);
  s(state_index::kThetaDot) = eta_dot(1);
  s(state_index::kR) = eta_dot(2);
}

}  // namespace

template <int NX>
RunResult run_closed_loop(const Scenario& s, const BasicControllerDesign<NX>& design,
                          const std::type_identity_t<BasicStepCallback<NX>>& on_step) {
  QUADMPC_MODEL_TYPES(NX);
  const auto wall_start = std::chrono::steady_clock::now();
  const ControllerConfig& cfg = s.controller;
  const int steps = static_cast<int>(s.control_steps());

  // The components, as the scenario names them.
  solvers::SolverSettings settings;
  settings.max_iterations = cfg.max_iterations;
  // The nonlinear MPC's QP changes with every relinearisation, and Ipopt's interior point warm
  // start is far off the central path of the new QP (on scenarios/nmpc_cross_wind.yaml at
  // t = 0.1 s: 296 iterations warm against 35 cold): the Ipopt backend solves its QPs cold. The
  // riccati backend keeps its warm start, whose bad starts it detects and drops itself.
  if (cfg.type == ControllerKind::kNmpc && cfg.solver == SolverKind::kIpopt) settings.warm_start = false;
  std::unique_ptr<solvers::BasicQpSolver<NX>> solver = solvers::make_solver<NX>(cfg.solver, settings);
  const solvers::BasicFaultInjectingSolver<NX>* faults = nullptr;
  if (cfg.fault_injection.fraction > 0.0) {
    auto wrapped = std::make_unique<solvers::BasicFaultInjectingSolver<NX>>(std::move(solver), cfg.fault_injection,
                                                                   Random::derive(s.seed, kFaultStream));
    faults = wrapped.get();
    solver = std::move(wrapped);
  }
  // The nonlinear MPC predicts with the rigid body; so does its observer, with the gain of the
  // linear design, so that the wind estimate is the one that makes that prediction right.
  const bool nonlinear = cfg.type == ControllerKind::kNmpc;
  const mpc::NmpcSettings nmpc{design.params, cfg.dt, cfg.nmpc.substeps, cfg.nmpc.iterations, cfg.nmpc.solver};
  const std::unique_ptr<mpc::BasicController<NX>> controller =
      mpc::make_controller(cfg.type, mpc_model(design, cfg), std::move(solver), settings, nonlinear ? &nmpc : nullptr);
  observer::BasicAugmentedModel<NX> observer_model = observer::augment(design.discrete);
  if constexpr (NX == kFullStates) {
    if (nonlinear) {
      observer_model.predict_state = [m = model::NonlinearModel(design.params, cfg.dt, cfg.nmpc.substeps)](
                                         const StateVector& x, const InputVector& u, const DisturbanceVector& d) {
        return m.step(x, u, d);
      };
    }
  }
  const std::unique_ptr<observer::BasicEstimator<NX>> estimator =
      observer::make_estimator(s.observer, observer::BasicEstimatorDesign<NX>{observer_model, design.observer.L,
                                                                              design.process_covariance,
                                                                              design.measurement_covariance});
  const std::unique_ptr<wind::WindModel> wind =
      wind::make_wind(s.wind, cfg.dt, Random::derive(s.seed, kWindStream));
  planner::ObstaclePlanner planner(s.obstacles, s.goal_position, planner_settings(s, design),
                                   Random(Random::derive(s.seed, kTiltStream)));
  target::BasicTargetSelector<NX> selector;
  // The paper model holds the yaw torque at zero; the full one regulates the yaw with it.
  const Eigen::MatrixXd input_equality =
      NX == kPaperStates ? Eigen::MatrixXd(mpc::yaw_torque_row().transpose()) : Eigen::MatrixXd(0, kInputs);
  selector.configure(target::BasicSteadyStateModel<NX>{design.discrete.A, design.discrete.B, design.discrete.Bd},
                     target::BasicTargetBounds<NX>{design.x_lb, design.x_ub, design.u_lb, design.u_ub},
                     input_equality);
  Random noise_rng(Random::derive(s.seed, kNoiseStream));
  FlightRecorder recorder(s, steps);

  // The plant: its own rigid body (plant.vehicle.*, the model's unless set) and rotors that lag
  // and are noisy (plant.rotor_*), each as strong as the model's rotor (F_max = m g / 2 of the
  // model), spinning at the plant's hover force at t = 0.
  const plant::QuadrotorParams plant_params = plant::QuadrotorParams::from(s.plant.vehicle, s.gravity);
  const double max_force = 2.0 * design.params.hover_force();
  plant::Rotors rotors(s.plant.rotor_time_constant, s.plant.rotor_force_std, max_force,
                       InputVector::Constant(std::min(plant_params.hover_force(), max_force)),
                       Random(Random::derive(s.seed, kRotorStream)));
  PlantState x = plant::hover_state(s.start_position);
  InputVector u_prev = InputVector::Zero();
  // The profile: each part's wall time, summed over the steps (a clock read between parts).
  LoopProfile profile;
  using Clock = std::chrono::steady_clock;
  Clock::time_point mark = wall_start;
  const auto lap = [&mark](double& part) {
    const Clock::time_point now = Clock::now();
    part += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };
  lap(profile.setup);
  for (int k = 0; k < steps; ++k) {
    LogRow row;
    StepFacts facts;
    row.t = std::round(k * cfg.dt * 1e9) / 1e9;  // [s], printed without binary noise (0.3, not 0.30000000000000004)
    row.x_true = x;
    row.d_true = wind->acceleration(row.t);
    lap(profile.wind);

    // 1. Measurement with seeded Gaussian noise; 2. the estimate (the current measurement
    // corrects the prediction made with the last input).
    observer::BasicEstimatorInput<NX> measured{model::plant_to_model<NX>(x), u_prev, model::plant_to_model<NX>(x),
                                               row.d_true};
    for (int i = 0; i < kStates; ++i)
      measured.y(i) += (i < 3 ? s.noise_position_std : s.noise_other_std) * noise_rng.normal();
    if constexpr (NX == kFullStates) {
      if (cfg.attitude_compensation) {
        to_euler_rates(measured.y);
        to_euler_rates(measured.x_true);
      }
    }
    row.y = measured.y.template head<kPaperStates>();
    if (k == 0) estimator->reset(measured);
    else estimator->update(measured);
    const StateVector x_hat = estimator->state();
    row.x_hat = x_hat.template head<kPaperStates>();
    row.d_hat = estimator->disturbance();
    lap(profile.observer);

    // 3. Halfplanes, stage and intermediate goal about the estimated position.
    const planner::Plan& plan = planner.plan(row.x_hat.head<2>(), row.t);
    facts.switched = plan.switched;
    row.goal = plan.goal_W;
    row.stage = plan.stage2 ? 2 : 1;
    row.halfplanes = plan.halfplanes;
    lap(profile.planner);

    // 4. Target for the current goal and the estimated wind; 5. the terminal level about it.
    target::BasicTargetResult<NX> tr;
    if (!nonlinear) tr = selector.select(plan.goal_W, row.d_hat, s.goal_yaw);
    if constexpr (NX == kFullStates) {
      // The nonlinear MPC's target: the rigid body at rest at the (intermediate) goal under the
      // estimated wind (the linear selector's tilt is a / g, the body's atan(a / g)).
      if (nonlinear) {
        // The target is exact when the trim is within the tilt and rotor bounds.
        const model::HoverTrim trim = model::hover_trim(design.params, s.goal_yaw, row.d_hat);
        tr.x_r.setZero();
        tr.x_r.template head<3>() = plan.goal_W;
        tr.x_r(state_index::kPhi) = trim.phi;
        tr.x_r(state_index::kTheta) = trim.theta;
        tr.x_r(state_index::kPsi) = s.goal_yaw;
        tr.u_r = trim.u;
        tr.exact = std::max(std::abs(trim.phi), std::abs(trim.theta)) <= cfg.max_tilt &&
                   (trim.u.array() >= design.u_lb.array()).all() && (trim.u.array() <= design.u_ub.array()).all();
      }
    }
    row.x_ref = tr.x_r.template head<kPaperStates>();
    row.target_exact = tr.exact;
    lap(profile.target);
    if (plan.stage2) {
      const planner::TerminalLevel tl = planner.terminal_level(tr.x_r, tr.u_r);
      row.terminal_level = tl.level;
      facts.terminal_c_max = tl.c_max;
      facts.terminal_binding = tl.binding;
    }
    lap(profile.planner);

    // 6. The controller.
    mpc::BasicControlInput<NX> in;
    in.x_hat = x_hat;
    in.d_hat = row.d_hat;
    in.x_r = tr.x_r;
    in.u_r = tr.u_r;
    in.regions = plan.regions;
    in.stage2 = plan.stage2;
    in.terminal_level = row.terminal_level;
    const Clock::time_point step_start = Clock::now();
    const mpc::ControlOutput out = controller->step(in);
    row.controller_time_ms = 1e3 * std::chrono::duration<double>(Clock::now() - step_start).count();
    lap(profile.controller);
    profile.solver += 1e-3 * out.solve_time_total_ms;
    row.solver_status = out.result.status;
    row.solver_error = out.result.error;
    row.solved_qp = out.solved_qp;
    row.solver_iterations = out.result.iterations;
    row.solve_time_ms = out.result.solve_time_ms;
    row.kkt_residual = out.result.residuals.max();
    row.input_source = out.source;
    row.terminal_relaxed = out.terminal_relaxed;
    row.soft_violation = out.max_soft_violation;
    facts.failed_solves = out.failed_solves;
    facts.fallback = out.fallback;
    InputVector u = out.u;
    if (!u.allFinite()) u.setZero();  // the controller guarantees finiteness; never trust blindly
    // The rotors get u, or with attitude compensation the forces that make the model's rotation
    // right over the period; the observer is told u (the model's input) either way.
    InputVector u_rotors = u;
    if constexpr (NX == kFullStates) {
      if (cfg.attitude_compensation) {
        u_rotors = model::compensate_attitude(design.params, u, angles(x_hat), rates(x_hat), cfg.dt);
        if (!u_rotors.allFinite()) u_rotors = u;  // W(eta) is singular at theta = +-pi/2 (a flipped vehicle)
      }
    }
    row.F = rotor_forces<NX>(u_rotors, design.params.hover_force(), max_force, cfg.tilt_compensation, x_hat);
    row.clearance = obstacles::clearance(s.obstacles, s.vehicle.radius, x.head<2>(), row.t);
    if (on_step) on_step(row, *controller);
    recorder.record(row, facts);
    if (plan.first_stage) recorder.record_halfplanes(*plan.first_stage);
    lap(profile.logging);

    // 7. Plant: the rotors follow the commanded forces, the wind is held over the period.
    rotors.begin_period(row.F);
    x = plant::simulate_period(plant_params, x, rotors, row.d_true, cfg.dt, s.plant.substeps);
    rotors.end_period(cfg.dt);
    u_prev = u;
    lap(profile.plant);
  }
  RunResult result = recorder.finish(x, faults ? faults->injected() : 0,
                                     std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  lap(profile.summary);
  // The solves inside the controller's step are the solver's share (every solve of the step:
  // a terminal relaxation solves twice, and the log reports the last).
  profile.controller -= profile.solver;
  result.profile = profile;
  return result;
}

template RunResult run_closed_loop(const Scenario&, const BasicControllerDesign<kPaperStates>&,
                                   const BasicStepCallback<kPaperStates>&);
template RunResult run_closed_loop(const Scenario&, const BasicControllerDesign<kFullStates>&,
                                   const BasicStepCallback<kFullStates>&);

RunResult run_scenario(const Scenario& s, const KeyLocations& where) {
  return visit_model(s.controller.model, [&](auto nx) {
    return run_closed_loop(s, design_controller<nx()>(s, where));
  });
}

}  // namespace quadmpc::sim
