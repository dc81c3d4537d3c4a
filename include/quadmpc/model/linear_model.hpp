#pragma once
// The controller's 10-state linear model: Jacobians of the plant at hover, reduced to
// s = [x, y, z, vx, vy, vz, phi, theta, phidot, thetadot] and u = F - m g/4, then discretized.
#include "quadmpc/common/types.hpp"
#include "quadmpc/plant/quadrotor.hpp"
#include "quadmpc/model/discretization.hpp"

namespace quadmpc::model {

/// Exact Jacobians of plant::dynamics at (x, F, a_wind) by forward-mode automatic differentiation.
struct PlantJacobians {
  PlantStateMatrix A;  ///< df/dx (12 x 12)
  PlantInputMatrix B;  ///< df/dF (12 x 4)
};
PlantJacobians plant_jacobians(const plant::QuadrotorParams& prm, const PlantState& x,
                               const InputVector& F, const Vector3& a_wind);

/// Which plant state each of the 10 controller states is (phidot, thetadot are the body rates
/// p, q: at hover W(eta) = I, so the two agree to first order).
inline constexpr int kPlantIndexOf[kStates] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10};

/// Continuous-time 10-state model at hover (any position, yaw 0).
struct ContinuousModel {
  StateMatrix Ac;
  InputMatrix Bc;
  DisturbanceMatrix Bdc;  ///< wind acceleration enters the velocities: [0; I3; 0]
};
ContinuousModel linearize_at_hover(const plant::QuadrotorParams& prm);

/// Discrete-time model s+ = A s + B u + B_d d over one period dt.
struct DiscreteModel {
  StateMatrix A;
  InputMatrix B;
  DisturbanceMatrix Bd;
  double dt = 0.0;
  Discretization method = Discretization::kZoh;
};
/// Forward Euler (the paper: A = I + Ac dt) or exact zero-order hold (matrix exponential of
/// [[Ac, Bc, Bdc], [0, 0, 0]] dt; the disturbance is held over the period like the input).
DiscreteModel discretize(const ContinuousModel& c, double dt, Discretization method);

/// Measurement of the 10 model states from the 12-state plant (no noise).
StateVector plant_to_model(const PlantState& x);

}  // namespace quadmpc::model
