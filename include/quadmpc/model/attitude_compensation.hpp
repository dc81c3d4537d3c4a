#pragma once
// Attitude compensation (controller.attitude_compensation, docs/model.md "Attitude
// compensation"): the full linear model's rotation made right by feedback linearisation of the
// rigid body, once per control period.
//
// The hover linearisation says eta'' = J^-1 tau for the ZYX Euler angles eta = (phi, theta, psi)
// with the rates omega = eta', which the rigid body obeys at hover only: away from it the Euler
// kinematics eta' = W(eta)^-1 omega and the gyroscopic torque omega x J omega couple the axes (a
// rolled vehicle that pitches turns about its vertical axis). With compensation the model's
// rate states are the Euler rates (the measured body rates turned by W^-1), and the rotor forces
// the controller asks for are turned into those whose torque gives the rigid body the model's
// eta'' = J^-1 tau_v, so that the three Euler angles are the model's three double integrators.
//
// The torque this needs, tau(t) = J (W(eta) eta'' + W'(eta, eta') eta') + omega x J omega, varies
// along the period while the rotors hold one command. The compensation holds the constant torque
// that puts the Euler angles where the model's path puts them at the period's end: the mean of
// tau(t) along that path weighted by the time left, (2 / dt^2) int (dt - t) tau(t) dt, by
// Simpson's rule. The angles then end the period within O(dt^4) of the model's, against O(dt^2)
// without compensation (tests/model/test_attitude_compensation.cpp).
#include "quadmpc/common/types.hpp"
#include "quadmpc/plant/quadrotor.hpp"

namespace quadmpc::model {

/// Euler rates eta' [rad/s] of ZYX angles eta [rad] for body rates omega [rad/s]:
/// eta' = W(eta)^-1 omega (the kinematics of plant::dynamics).
Vector3 euler_rates(const Vector3& eta, const Vector3& omega);
/// Body rates omega [rad/s] for Euler rates eta' [rad/s]: omega = W(eta) eta'.
Vector3 body_rates(const Vector3& eta, const Vector3& eta_dot);

/// The body torque [N m] that gives the rigid body with inertia J [kg m^2] the Euler angle
/// accelerations eta_ddot [rad/s^2] at attitude eta and Euler rates eta_dot.
Vector3 required_torque(const Vector3& J, const Vector3& eta, const Vector3& eta_dot, const Vector3& eta_ddot);

/// The rotor force deviations [N] to hold over a period dt [s] for the linear model's input
/// deviations u_v [N], at attitude eta [rad] and Euler rates eta_dot [rad/s]: the same total
/// thrust, and the torque that gives the rigid body with the parameters prm (the model's) the
/// model's Euler angles at the period's end (the constant eta'' = J^-1 tau(u_v) held from
/// (eta, eta_dot)). dt = 0 gives the torque of the instant. Not clipped to the rotor bounds.
InputVector compensate_attitude(const plant::QuadrotorParams& prm, const InputVector& u_v, const Vector3& eta,
                                const Vector3& eta_dot, double dt);

}  // namespace quadmpc::model
