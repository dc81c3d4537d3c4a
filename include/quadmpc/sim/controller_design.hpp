#pragma once
// Everything the controller needs that is computed once per scenario, before the loop:
// the linear model, weights, DARE terminal cost and LQR gain, constraint bounds, the observer
// gain and the structural checks, and the terminal level at the final goal.
#include <string>
#include <vector>

#include "quadmpc/design/riccati.hpp"
#include "quadmpc/design/terminal_set.hpp"
#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/mpc/mpc_controller.hpp"
#include "quadmpc/observer/kalman.hpp"
#include "quadmpc/observer/luenberger.hpp"
#include "quadmpc/planner/obstacle_planner.hpp"
#include "quadmpc/plant/quadrotor.hpp"
#include "quadmpc/scenario/loader.hpp"
#include "quadmpc/scenario/scenario.hpp"

namespace quadmpc::sim {

/// The design for the model with NX states (controller.model).
template <int NX>
struct BasicControllerDesign {
  QUADMPC_MODEL_TYPES(NX);
  plant::QuadrotorParams params;
  model::BasicContinuousModel<NX> continuous;
  model::BasicDiscreteModel<NX> discrete;
  StateMatrix Q = StateMatrix::Identity();        ///< stage weight on the state error
  InputWeightMatrix R = InputWeightMatrix::Identity();  ///< stage weight on the input error
  design::BasicDareResult<NX> dare;                        ///< P, K (u = -K e), residual
  int controllability_rank = 0;                   ///< of (A, B), nx wanted
  observer::BasicObserverDesign<NX> observer;     ///< L, achieved eigenvalues, Hautus rank
  observer::ProcessCovarianceN<NX> process_covariance;          ///< W of the Kalman design (observer.kalman.*)
  observer::MeasurementCovarianceN<NX> measurement_covariance;  ///< V of the Kalman design (noise.*, floored)
  StateVector x_lb, x_ub;                         ///< tilt bounds on phi, theta [rad]
  InputVector u_lb, u_ub;                         ///< rotor force deviation bounds [N]
  double inflation = 0.0;                         ///< vehicle radius + margin [m]
  /// Terminal level at the final goal (hover target, no wind), halfplanes facing the goal.
  design::TerminalLevel terminal_at_goal;
  double terminal_level = 0.0;                    ///< the configured c
};
using ControllerDesign = BasicControllerDesign<kStates>;

/// The state count of controller.model.
constexpr int model_states(ControllerModel m) { return m == ControllerModel::kFull ? kFullStates : kPaperStates; }

/// f(std::integral_constant<int, NX>{}) for the scenario's controller.model: the one place that
/// turns the key into the size the templates are instantiated for.
template <class F>
decltype(auto) visit_model(ControllerModel m, F&& f) {
  if (m == ControllerModel::kFull) return f(std::integral_constant<int, kFullStates>{});
  return f(std::integral_constant<int, kPaperStates>{});
}

/// Weights as matrices: Q = diag(xy, xy, z, v, v, v, angle, angle, rate, rate) (the full model
/// adds angle and rate for psi and r), R = input I4.
template <int NX = kStates>
StateMatrixN<NX> state_weight(const Weights& w);
InputWeightMatrix input_weight(const Weights& w);

/// Halfplanes of the standing cylinders facing point p (no tilt) as terminal-set rows (the
/// moving ones are not frozen in stage 2, so they are not rows of the terminal set).
std::vector<design::PositionHalfplane> halfplanes_facing(const Scenario& s, double inflation,
                                                         const Eigen::Vector2d& p);

/// Computes the design. A design that cannot work with this scenario (DARE or placement failure,
/// configured c above c_max) throws InputError at the position of the key responsible. NX must
/// be the scenario's model_states(controller.model) (std::invalid_argument otherwise).
template <int NX = kStates>
BasicControllerDesign<NX> design_controller(const Scenario& s, const KeyLocations& where = {});

/// The part of the design that many flights share (a Monte Carlo over seeds, forests and winds):
/// the model, weights, DARE, observer gain and covariances, bounds and inflation; everything
/// but terminal_at_goal, which depends on the goal and the obstacles. It reads only the keys
/// design_key keeps. Throws as design_controller does.
template <int NX = kStates>
BasicControllerDesign<NX> shared_design(const Scenario& s, const KeyLocations& where = {});

/// The design of s from a shared part computed for any scenario with the same design_key:
/// equal, field for field, to design_controller(s, where) (tests/sim/test_design_cache.cpp).
template <int NX = kStates>
BasicControllerDesign<NX> design_controller(const Scenario& s, const KeyLocations& where,
                                            const BasicControllerDesign<NX>& shared);

/// What shared_design depends on, as text: the resolved YAML of s with the keys of one flight
/// (name, seed, duration, start, goal position and tolerance, obstacles, wind, plant, forest)
/// set to fixed values. Two scenarios with the same key have the same shared design.
std::string design_key(const Scenario& s);

/// The MPC's data from a design and the scenario's controller settings (weights, bounds,
/// horizons, soft penalty): what MpcController is built from.
template <int NX>
mpc::BasicMpcModel<NX> mpc_model(const BasicControllerDesign<NX>& d, const ControllerConfig& cfg);

/// The obstacle planner's settings from the scenario's controller keys and the design (inflation,
/// DARE P and K, input bounds).
template <int NX>
planner::PlannerSettings planner_settings(const Scenario& s, const BasicControllerDesign<NX>& d);

}  // namespace quadmpc::sim
