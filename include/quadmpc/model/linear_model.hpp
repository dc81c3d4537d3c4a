#pragma once
// The controller's linear models (controller.model, docs/model.md): Jacobians of the plant at
// hover, reduced to the model's states and u = F - m g/4, then discretized.
//   paper (10): s = [x, y, z, vx, vy, vz, phi, theta, phidot, thetadot], at yaw 0;
//   full  (12): the same ten, then psi, r, at the yaw goal.yaw.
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

/// Which plant state each controller state is (phidot, thetadot are the body rates p, q: at
/// hover W(eta) = I, so the two agree to first order; likewise psidot and r).
template <int NX>
struct ModelStates;
template <>
struct ModelStates<kPaperStates> {
  static constexpr int plant_index[kPaperStates] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10};
};
template <>
struct ModelStates<kFullStates> {
  static constexpr int plant_index[kFullStates] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 8, 11};
};
/// The paper model's.
inline constexpr const int (&kPlantIndexOf)[kStates] = ModelStates<kStates>::plant_index;

/// Continuous-time model at hover (any position).
template <int NX>
struct BasicContinuousModel {
  StateMatrixN<NX> Ac;
  InputMatrixN<NX> Bc;
  DisturbanceMatrixN<NX> Bdc;  ///< wind acceleration enters the velocities: [0; I3; 0]
};
using ContinuousModel = BasicContinuousModel<kStates>;

/// The paper's 10-state model at hover, yaw 0.
ContinuousModel linearize_at_hover(const plant::QuadrotorParams& prm);
/// The full 12-state model at hover with yaw `yaw` [rad] (the psi column is zero at hover, so
/// the model holds for the absolute psi).
BasicContinuousModel<kFullStates> linearize_full_at_hover(const plant::QuadrotorParams& prm, double yaw);

/// Discrete-time model s+ = A s + B u + B_d d over one period dt.
template <int NX>
struct BasicDiscreteModel {
  StateMatrixN<NX> A;
  InputMatrixN<NX> B;
  DisturbanceMatrixN<NX> Bd;
  double dt = 0.0;
  Discretization method = Discretization::kZoh;
};
using DiscreteModel = BasicDiscreteModel<kStates>;

/// Forward Euler (the paper: A = I + Ac dt) or exact zero-order hold (matrix exponential of
/// [[Ac, Bc, Bdc], [0, 0, 0]] dt; the disturbance is held over the period like the input).
template <int NX>
BasicDiscreteModel<NX> discretize(const BasicContinuousModel<NX>& c, double dt, Discretization method);

/// Measurement of the NX model states from the 12-state plant (no noise).
template <int NX = kStates>
StateVectorN<NX> plant_to_model(const PlantState& x) {
  StateVectorN<NX> s;
  for (int i = 0; i < NX; ++i) s(i) = x(ModelStates<NX>::plant_index[i]);
  return s;
}

}  // namespace quadmpc::model
