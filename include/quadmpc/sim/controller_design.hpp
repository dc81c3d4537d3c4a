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

struct ControllerDesign {
  plant::QuadrotorParams params;
  model::ContinuousModel continuous;
  model::DiscreteModel discrete;
  StateMatrix Q = StateMatrix::Identity();        ///< stage weight on the state error
  InputWeightMatrix R = InputWeightMatrix::Identity();  ///< stage weight on the input error
  design::DareResult dare;                        ///< P, K (u = -K e), residual
  int controllability_rank = 0;                   ///< of (A, B), 10 wanted
  observer::ObserverDesign observer;              ///< L, achieved eigenvalues, Hautus rank
  observer::ProcessCovariance process_covariance;          ///< W of the Kalman design (observer.kalman.*)
  observer::MeasurementCovariance measurement_covariance;  ///< V of the Kalman design (noise.*, floored)
  StateVector x_lb, x_ub;                         ///< tilt bounds on phi, theta [rad]
  InputVector u_lb, u_ub;                         ///< rotor force deviation bounds [N]
  double inflation = 0.0;                         ///< vehicle radius + margin [m]
  /// Terminal level at the final goal (hover target, no wind), halfplanes facing the goal.
  design::TerminalLevel terminal_at_goal;
  double terminal_level = 0.0;                    ///< the configured c
};

/// Weights as matrices: Q = diag(xy, xy, z, v, v, v, angle, angle, rate, rate), R = input I4.
StateMatrix state_weight(const Weights& w);
InputWeightMatrix input_weight(const Weights& w);

/// Halfplanes facing point p (no tilt) as terminal-set rows.
std::vector<design::PositionHalfplane> halfplanes_facing(const Scenario& s, double inflation,
                                                         const Eigen::Vector2d& p);

/// Computes the design. A design that cannot work with this scenario (DARE or placement failure,
/// configured c above c_max) throws InputError at the position of the key responsible.
ControllerDesign design_controller(const Scenario& s, const KeyLocations& where = {});

/// The MPC's data from a design and the scenario's controller settings (weights, bounds,
/// horizons, soft penalty): what MpcController is built from.
mpc::MpcModel mpc_model(const ControllerDesign& d, const ControllerConfig& cfg);

/// The obstacle planner's settings from the scenario's controller keys and the design (inflation,
/// DARE P and K, input bounds).
planner::PlannerSettings planner_settings(const Scenario& s, const ControllerDesign& d);

}  // namespace quadmpc::sim
