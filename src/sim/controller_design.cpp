#include "quadmpc/sim/controller_design.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "quadmpc/common/error.hpp"
#include "quadmpc/design/rank.hpp"
#include "quadmpc/obstacles/convexify.hpp"
#include "quadmpc/ocp/ocp_qp.hpp"

namespace quadmpc::sim {

template <int NX>
StateMatrixN<NX> state_weight(const Weights& w) {
  StateVectorN<NX> d;
  if constexpr (NX == kFullStates) {
    d << w.position_xy, w.position_xy, w.position_z, w.velocity, w.velocity, w.velocity, w.angle,
        w.angle, w.angular_rate, w.angular_rate, w.yaw, w.yaw_rate;
  } else {
    d << w.position_xy, w.position_xy, w.position_z, w.velocity, w.velocity, w.velocity, w.angle,
        w.angle, w.angular_rate, w.angular_rate;
  }
  return d.asDiagonal();
}

InputWeightMatrix input_weight(const Weights& w) {
  return InputWeightMatrix::Identity() * w.input;
}

std::vector<design::PositionHalfplane> halfplanes_facing(const Scenario& s, double inflation,
                                                         const Eigen::Vector2d& p) {
  // The standing cylinders only: stage 2 freezes theirs, and keeps predicting the moving ones'.
  std::vector<design::PositionHalfplane> out;
  for (const Cylinder& c : s.obstacles) {
    if (c.moving()) continue;
    const obstacles::Halfplane h = obstacles::tangent_halfplane(c, inflation, p, 0.0, 0);
    out.push_back({h.normal, h.offset});
  }
  return out;
}

template <int NX>
BasicControllerDesign<NX> shared_design(const Scenario& s, const KeyLocations& where) {
  QUADMPC_MODEL_TYPES(NX);
  if (model_states(s.controller.model) != NX)
    throw std::invalid_argument("design_controller<" + std::to_string(NX) + "> for controller.model: " +
                                std::string(enum_name(s.controller.model)));
  BasicControllerDesign<NX> d;
  const auto& c = s.controller;
  d.params = plant::QuadrotorParams::from(s.vehicle, s.gravity);
  if constexpr (NX == kFullStates) d.continuous = model::linearize_full_at_hover(d.params, s.goal_yaw);
  else d.continuous = model::linearize_at_hover(d.params);
  d.discrete = model::discretize(d.continuous, c.dt, c.discretization);
  d.Q = state_weight<NX>(c.weights);
  d.R = input_weight(c.weights);
  d.controllability_rank = design::controllability_rank(d.discrete.A, d.discrete.B);

  d.dare = design::solve_dare(d.discrete.A, d.discrete.B, d.Q, d.R);
  if (!d.dare.ok) {
    // Whose fault: if the default weights fail on this model too, the model is (its period: the
    // hover model is controllable for any valid vehicle, but a very short period makes the DARE
    // numerically singular); otherwise these weights are.
    const design::BasicDareResult<NX> reference = design::solve_dare<NX>(
        d.discrete.A, d.discrete.B, state_weight<NX>(Weights{}), input_weight(Weights{}));
    if (!reference.ok)
      throw where.error("controller.dt", "no stabilising Riccati solution at this control period, even with the "
                                         "default weights (" + d.dare.error + ")");
    throw where.error("controller.weights", "no stabilising Riccati solution for these weights (" + d.dare.error + ")");
  }

  d.process_covariance = observer::process_covariance<NX>(s.observer.kalman, c.dt);
  d.measurement_covariance = observer::measurement_covariance<NX>(s.noise_position_std, s.noise_other_std);
  d.observer = s.observer.design == ObserverDesignMethod::kKalman
                   ? observer::design_kalman(d.discrete, d.process_covariance, d.measurement_covariance)
                   : observer::design_observer(d.discrete, s.observer.eigenvalues, s.observer.design);
  if (!d.observer.ok && s.observer.type == EstimatorKind::kLuenberger) {  // the gain the loop will run
    if (s.observer.design == ObserverDesignMethod::kKalman)
      throw where.error("observer.kalman", "Kalman design failed (" + d.observer.error + ")");
    throw where.error("observer.eigenvalues", "pole placement failed (" + d.observer.error + ")");
  }

  const double hover = d.params.hover_force();
  d.u_lb = InputVector::Constant(-hover);  // rotor force >= 0
  d.u_ub = InputVector::Constant(hover);   // rotor force <= m g / 2
  d.x_lb = StateVector::Constant(-ocp::kInf);
  d.x_ub = StateVector::Constant(ocp::kInf);
  d.x_lb(state_index::kPhi) = d.x_lb(state_index::kTheta) = -c.max_tilt;
  d.x_ub(state_index::kPhi) = d.x_ub(state_index::kTheta) = c.max_tilt;
  d.inflation = obstacles::inflation(s.vehicle.radius, c.obstacle_margin);
  d.terminal_level = c.stage2_terminal_level;
  return d;
}

template <int NX>
BasicControllerDesign<NX> design_controller(const Scenario& s, const KeyLocations& where,
                                            const BasicControllerDesign<NX>& shared) {
  QUADMPC_MODEL_TYPES(NX);
  BasicControllerDesign<NX> d = shared;
  const auto& c = s.controller;
  StateVector s_r = StateVector::Zero();
  s_r.template head<3>() = s.goal_position;
  if constexpr (NX == kFullStates) s_r(state_index::kPsi) = s.goal_yaw;
  const auto rows = design::terminal_constraints(
      s_r, InputVector::Zero(), d.dare.K, c.max_tilt, d.u_lb, d.u_ub,
      halfplanes_facing(s, d.inflation, s.goal_position.head<2>()));
  d.terminal_at_goal = design::largest_terminal_level(d.dare.P, rows);
  if (c.stage2_terminal_level > d.terminal_at_goal.c_max) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "terminal level above the largest safe level (expected c <= c_max = "
        << d.terminal_at_goal.c_max << ", bound by " << d.terminal_at_goal.binding << ", got "
        << c.stage2_terminal_level << ")";
    throw where.error("controller.stage2.terminal_level", msg.str());
  }
  return d;
}

template <int NX>
BasicControllerDesign<NX> design_controller(const Scenario& s, const KeyLocations& where) {
  return design_controller<NX>(s, where, shared_design<NX>(s, where));
}

std::string design_key(const Scenario& s) {
  Scenario k = s;  // every key that shared_design does not read, set to one value
  k.name = "design";
  k.seed = 0;
  k.duration = 1.0;
  k.start_position = Vector3::Zero();
  k.goal_position = Vector3::Zero();
  k.goal_tolerance = 1.0;
  k.obstacles.clear();
  k.wind = WindConfig{};
  k.plant = PlantConfig{};
  k.forest = ForestConfig{};
  return to_yaml(k);
}

template <int NX>
planner::PlannerSettings planner_settings(const Scenario& s, const BasicControllerDesign<NX>& d) {
  planner::PlannerSettings p;
  p.inflation = d.inflation;
  p.random_tilt = s.controller.random_tilt;
  p.switch_margin = s.controller.stage2_switch_margin;
  p.dt = s.controller.dt;
  p.stage1_horizon = s.controller.stage1_horizon;
  p.stage2_horizon = s.controller.stage2_horizon;
  p.predict_motion = s.controller.predict_obstacles;
  p.terminal_level = s.controller.stage2_terminal_level;
  p.max_tilt = s.controller.max_tilt;
  p.P = d.dare.P;
  p.K = d.dare.K;
  p.u_lb = d.u_lb;
  p.u_ub = d.u_ub;
  return p;
}

template <int NX>
mpc::BasicMpcModel<NX> mpc_model(const BasicControllerDesign<NX>& d, const ControllerConfig& cfg) {
  mpc::BasicMpcModel<NX> mm;
  mm.A = d.discrete.A;
  mm.B = d.discrete.B;
  mm.Bd = d.discrete.Bd;
  mm.Q = d.Q;
  mm.R = d.R;
  mm.P = d.dare.P;
  mm.K = d.dare.K;
  mm.x_lb = d.x_lb;
  mm.x_ub = d.x_ub;
  mm.u_lb = d.u_lb;
  mm.u_ub = d.u_ub;
  mm.soft_penalty = cfg.soft_penalty;
  mm.stage1_horizon = cfg.stage1_horizon;
  mm.stage2_horizon = cfg.stage2_horizon;
  mm.zero_yaw_torque = NX == kPaperStates;  // the full model regulates the yaw with the torque
  return mm;
}

#define QUADMPC_DESIGN_INSTANTIATE(NX)                                                                    \
  template StateMatrixN<NX> state_weight<NX>(const Weights&);                                          \
  template BasicControllerDesign<NX> shared_design<NX>(const Scenario&, const KeyLocations&);           \
  template BasicControllerDesign<NX> design_controller<NX>(const Scenario&, const KeyLocations&);       \
  template BasicControllerDesign<NX> design_controller<NX>(const Scenario&, const KeyLocations&,        \
                                                           const BasicControllerDesign<NX>&);          \
  template planner::PlannerSettings planner_settings(const Scenario&, const BasicControllerDesign<NX>&); \
  template mpc::BasicMpcModel<NX> mpc_model(const BasicControllerDesign<NX>&, const ControllerConfig&);
QUADMPC_DESIGN_INSTANTIATE(kPaperStates)
QUADMPC_DESIGN_INSTANTIATE(kFullStates)
#undef QUADMPC_DESIGN_INSTANTIATE

}  // namespace quadmpc::sim
