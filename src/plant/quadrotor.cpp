#include "quadmpc/plant/quadrotor.hpp"

namespace quadmpc::plant {

QuadrotorParams QuadrotorParams::from(const VehicleParams& v, double gravity) {
  QuadrotorParams p;
  p.mass = v.mass;
  p.arm_length = v.arm_length;
  p.inertia = v.inertia;
  p.yaw_moment_coefficient = v.yaw_moment_coefficient;
  p.gravity = gravity;
  return p;
}

PlantState rk4_step(const QuadrotorParams& prm, const PlantState& x, const InputVector& F,
                    const Vector3& a_wind, double h) {
  const PlantState k1 = dynamics<double>(prm, x, F, a_wind);
  const PlantState k2 = dynamics<double>(prm, x + 0.5 * h * k1, F, a_wind);
  const PlantState k3 = dynamics<double>(prm, x + 0.5 * h * k2, F, a_wind);
  const PlantState k4 = dynamics<double>(prm, x + h * k3, F, a_wind);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

PlantState simulate_period(const QuadrotorParams& prm, const PlantState& x, const InputVector& F,
                           const Vector3& a_wind, double dt, int substeps) {
  PlantState xs = x;
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) xs = rk4_step(prm, xs, F, a_wind, h);
  return xs;
}

PlantState simulate_period(const QuadrotorParams& prm, const PlantState& x, const Rotors& rotors,
                           const Vector3& a_wind, double dt, int substeps) {
  if (rotors.ideal()) return simulate_period(prm, x, rotors.force(0.0), a_wind, dt, substeps);
  PlantState xs = x;
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) {
    const double s = i * h;
    const PlantState k1 = dynamics<double>(prm, xs, rotors.force(s), a_wind);
    const InputVector F_mid = rotors.force(s + 0.5 * h);
    const PlantState k2 = dynamics<double>(prm, xs + 0.5 * h * k1, F_mid, a_wind);
    const PlantState k3 = dynamics<double>(prm, xs + 0.5 * h * k2, F_mid, a_wind);
    const PlantState k4 = dynamics<double>(prm, xs + h * k3, rotors.force(s + h), a_wind);
    xs += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return xs;
}

PlantState hover_state(const Vector3& p_W) {
  PlantState x = PlantState::Zero();
  x.head<3>() = p_W;
  return x;
}

}  // namespace quadmpc::plant
