#include "quadmpc/model/attitude_compensation.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace quadmpc::model {

namespace {

/// [T; tau] of the rotor forces F (plant::dynamics: tau_x = L (F2 - F4), tau_y = L (F3 - F1),
/// tau_z = kappa (F1 - F2 + F3 - F4)).
Eigen::Vector4d wrench(const plant::QuadrotorParams& prm, const InputVector& F) {
  const double L = prm.arm_length, k = prm.yaw_moment_coefficient;
  return {F.sum(), L * (F(1) - F(3)), L * (F(2) - F(0)), k * (F(0) - F(1) + F(2) - F(3))};
}

/// The rotor forces of thrust T and torque tau: wrench's inverse.
InputVector forces(const plant::QuadrotorParams& prm, double T, const Vector3& tau) {
  const double sum_13 = 0.5 * (T + tau(2) / prm.yaw_moment_coefficient);  // F1 + F3
  const double sum_24 = 0.5 * (T - tau(2) / prm.yaw_moment_coefficient);  // F2 + F4
  const double dx = 0.5 * tau(0) / prm.arm_length, dy = 0.5 * tau(1) / prm.arm_length;
  return {0.5 * sum_13 - dy, 0.5 * sum_24 + dx, 0.5 * sum_13 + dy, 0.5 * sum_24 - dx};
}

}  // namespace

Vector3 euler_rates(const Vector3& eta, const Vector3& omega) {
  const double sphi = std::sin(eta(0)), cphi = std::cos(eta(0)), cth = std::cos(eta(1)), tth = std::tan(eta(1));
  const double p = omega(0), q = omega(1), r = omega(2);
  return {p + (q * sphi + r * cphi) * tth, q * cphi - r * sphi, (q * sphi + r * cphi) / cth};
}

Vector3 body_rates(const Vector3& eta, const Vector3& eta_dot) {
  const double sphi = std::sin(eta(0)), cphi = std::cos(eta(0)), sth = std::sin(eta(1)), cth = std::cos(eta(1));
  const double dphi = eta_dot(0), dth = eta_dot(1), dpsi = eta_dot(2);
  return {dphi - dpsi * sth, dth * cphi + dpsi * sphi * cth, -dth * sphi + dpsi * cphi * cth};
}

Vector3 required_torque(const Vector3& J, const Vector3& eta, const Vector3& eta_dot, const Vector3& eta_ddot) {
  const double sphi = std::sin(eta(0)), cphi = std::cos(eta(0)), sth = std::sin(eta(1)), cth = std::cos(eta(1));
  const double dphi = eta_dot(0), dth = eta_dot(1), dpsi = eta_dot(2);
  // omega' = W eta'' + W' eta', with W' the time derivative of W along eta'.
  const Vector3 w_dot_eta_dot(-cth * dth * dpsi, -sphi * dphi * dth + (cphi * cth * dphi - sphi * sth * dth) * dpsi,
                              -cphi * dphi * dth - (sphi * cth * dphi + cphi * sth * dth) * dpsi);
  const Vector3 omega = body_rates(eta, eta_dot);
  const Vector3 omega_dot = body_rates(eta, eta_ddot) + w_dot_eta_dot;
  return J.cwiseProduct(omega_dot) + omega.cross(J.cwiseProduct(omega));
}

InputVector compensate_attitude(const plant::QuadrotorParams& prm, const InputVector& u_v, const Vector3& eta,
                                const Vector3& eta_dot, double dt) {
  const Eigen::Vector4d w = wrench(prm, u_v);  // [T - m g; tau_v]: the hover forces carry no torque
  const Vector3& J = prm.inertia;
  const Vector3 a = w.tail<3>().cwiseQuotient(J);  // the model's eta''
  // Simpson's rule for (2 / dt^2) int_0^dt (dt - t) tau(t) dt on the nodes 0, dt/2, dt: the
  // weights (1/6, 4/6, 1/6) times 2 (1 - t/dt).
  constexpr double kNodes[2] = {0.0, 0.5}, kWeights[2] = {1.0 / 3.0, 2.0 / 3.0};
  Vector3 tau = Vector3::Zero();
  for (int i = 0; i < 2; ++i) {
    const double t = kNodes[i] * dt;
    tau += kWeights[i] * required_torque(J, eta + eta_dot * t + 0.5 * a * t * t, eta_dot + a * t, a);
  }
  return forces(prm, w(0), tau);
}

}  // namespace quadmpc::model
