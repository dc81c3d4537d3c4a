#pragma once
// The controller's nonlinear model (controller.type: nmpc, docs/model.md "Nonlinear MPC"): the
// plant's rigid body in the full model's state order
//   s = [x, y, z, vx, vy, vz, phi, theta, p, q, psi, r]
// (the full linear model's phidot, thetadot are the body rates p, q here, exactly), the input
// u = F - m g / 4 [N] per rotor, the wind acceleration d [m/s^2] a parameter held over the period,
// integrated over one control period dt by `substeps` RK4 steps (as the plant is, with its own
// substeps). Its sensitivities are exact derivatives of that integrator by forward automatic
// differentiation.
#include "quadmpc/common/types.hpp"
#include "quadmpc/plant/quadrotor.hpp"

namespace quadmpc::model {

class NonlinearModel {
 public:
  using State = StateVectorN<kFullStates>;
  using StateJacobian = StateMatrixN<kFullStates>;   ///< d s+ / d s
  using InputJacobian = InputMatrixN<kFullStates>;   ///< d s+ / d u

  /// dt [s] > 0, substeps >= 1 (std::invalid_argument otherwise).
  NonlinearModel(const plant::QuadrotorParams& params, double dt, int substeps);

  /// s+ = phi(s, u, d) over one period.
  State step(const State& s, const InputVector& u, const DisturbanceVector& d) const;
  /// s+ and its sensitivities A = d s+/d s, B = d s+/d u at (s, u, d).
  State linearize(const State& s, const InputVector& u, const DisturbanceVector& d, StateJacobian& A,
                  InputJacobian& B) const;

  const plant::QuadrotorParams& params() const { return params_; }
  double dt() const { return dt_; }
  int substeps() const { return substeps_; }

 private:
  plant::QuadrotorParams params_;
  double dt_;
  int substeps_;
};

/// The model at rest under a steady wind d at yaw psi: the thrust m |g e3 - d| points along
/// g e3 - d, spread equally over the rotors (no torque), and the tilt (phi, theta) is the ZYX
/// attitude that turns the body z axis that way at this yaw.
struct HoverTrim {
  double phi = 0.0;     ///< [rad]
  double theta = 0.0;   ///< [rad]
  InputVector u = InputVector::Zero();  ///< equal rotor force deviations [N]
};
HoverTrim hover_trim(const plant::QuadrotorParams& params, double yaw, const DisturbanceVector& d);

}  // namespace quadmpc::model
