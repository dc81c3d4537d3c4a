#pragma once
// The simulation truth: the 12-state nonlinear rigid body of docs/model.md ("Plant"), "+" layout.
//   m dv_W/dt = R(eta) [0, 0, F1+F2+F3+F4] - [0, 0, m g] + m a_wind
//   I domega_B/dt = tau - omega_B x (I omega_B),  tau = [L(F2-F4), L(F3-F1), kappa(F1-F2+F3-F4)]
//   deta/dt = W(eta) omega_B,  ZYX Euler angles, R = Rz(psi) Ry(theta) Rx(phi)
#include <cmath>

#include "quadmpc/common/types.hpp"
#include "quadmpc/plant/rotors.hpp"
#include "quadmpc/plant/vehicle.hpp"

namespace quadmpc::plant {

/// Parameters the dynamics need (a copy of the vehicle's, plus gravity).
struct QuadrotorParams {
  double mass = 0.468;                             ///< [kg]
  double arm_length = 0.225;                       ///< [m]
  Vector3 inertia{4.856e-3, 4.856e-3, 8.801e-3};   ///< [kg m^2]
  double yaw_moment_coefficient = 0.0383;          ///< [m]
  double gravity = 9.81;                           ///< [m/s^2]

  static QuadrotorParams from(const VehicleParams& v, double gravity);
  double hover_force() const { return mass * gravity / 4.0; }  ///< per rotor [N]
};

/// dx/dt for state x (12), rotor forces F (4) [N], wind acceleration a (3) [m/s^2].
/// Templated on the scalar so automatic differentiation can produce the exact Jacobians.
template <typename Scalar>
Eigen::Matrix<Scalar, kPlantStates, 1> dynamics(const QuadrotorParams& prm,
                                               const Eigen::Matrix<Scalar, kPlantStates, 1>& x,
                                               const Eigen::Matrix<Scalar, kInputs, 1>& F,
                                               const Eigen::Matrix<Scalar, 3, 1>& a_wind) {
  using std::cos;
  using std::sin;
  using std::tan;
  using namespace plant_index;
  const Scalar phi = x(kPhi), theta = x(kTheta), psi = x(kPsi);
  const Scalar p = x(kP), q = x(kQ), r = x(kR);
  const Scalar cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
  const Scalar cpsi = cos(psi), spsi = sin(psi);
  const Scalar thrust = F(0) + F(1) + F(2) + F(3);

  Eigen::Matrix<Scalar, kPlantStates, 1> dx;
  dx(kX) = x(kVx);
  dx(kY) = x(kVy);
  dx(kZ) = x(kVz);
  // Third column of R = Rz(psi) Ry(theta) Rx(phi) times the thrust.
  const Scalar m = Scalar(prm.mass);
  dx(kVx) = (cpsi * sth * cphi + spsi * sphi) * thrust / m + a_wind(0);
  dx(kVy) = (spsi * sth * cphi - cpsi * sphi) * thrust / m + a_wind(1);
  dx(kVz) = (cth * cphi) * thrust / m - Scalar(prm.gravity) + a_wind(2);
  // Euler kinematics, ZYX: eta_dot = W(eta) omega_B.
  dx(kPhi) = p + (q * sphi + r * cphi) * tan(theta);
  dx(kTheta) = q * cphi - r * sphi;
  dx(kPsi) = (q * sphi + r * cphi) / cth;
  // Rigid body: I omega_dot = tau - omega x (I omega), I diagonal.
  const Scalar L = Scalar(prm.arm_length);
  const Scalar Ixx = Scalar(prm.inertia(0)), Iyy = Scalar(prm.inertia(1)), Izz = Scalar(prm.inertia(2));
  const Scalar tau_x = L * (F(1) - F(3));
  const Scalar tau_y = L * (F(2) - F(0));
  const Scalar tau_z = Scalar(prm.yaw_moment_coefficient) * (F(0) - F(1) + F(2) - F(3));
  dx(kP) = (tau_x - (q * r * Izz - r * q * Iyy)) / Ixx;
  dx(kQ) = (tau_y - (r * p * Ixx - p * r * Izz)) / Iyy;
  dx(kR) = (tau_z - (p * q * Iyy - q * p * Ixx)) / Izz;
  return dx;
}

/// One RK4 step of length h [s] with F and the wind held constant.
PlantState rk4_step(const QuadrotorParams& prm, const PlantState& x, const InputVector& F,
                    const Vector3& a_wind, double h);

/// Advances x over one control period dt [s] in `substeps` RK4 steps.
PlantState simulate_period(const QuadrotorParams& prm, const PlantState& x, const InputVector& F,
                           const Vector3& a_wind, double dt, int substeps);

/// Advances x over one control period dt [s] in `substeps` RK4 steps, each stage with the forces
/// the rotors apply at its time into the period (rotors.hpp: lag, noise, bounds).
PlantState simulate_period(const QuadrotorParams& prm, const PlantState& x, const Rotors& rotors,
                           const Vector3& a_wind, double dt, int substeps);

/// Hover at position p_W: all other states zero.
PlantState hover_state(const Vector3& p_W);

}  // namespace quadmpc::plant
