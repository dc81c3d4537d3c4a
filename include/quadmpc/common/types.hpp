#pragma once
// Eigen aliases shared by every component, defined once.
//
// Plant (simulation truth), 12 states, world frame W, body frame B:
//   [p_W (3) m, v_W (3) m/s, eta = (phi, theta, psi) (3) rad, omega_B = (p, q, r) (3) rad/s]
// Controller model, 10 states (yaw dropped, paper Sec. II / docs/model.md):
//   s = [x, y, z, vx, vy, vz, phi, theta, phidot, thetadot]
// Inputs: 4 rotor forces F1..F4 [N] for the plant; the controller uses the deviation
//   u = F - m g / 4 [N].
#include <Eigen/Core>

namespace quadmpc {

inline constexpr int kPlantStates = 12;  ///< nonlinear plant state dimension
inline constexpr int kStates = 10;       ///< controller model state dimension (nx)
inline constexpr int kInputs = 4;        ///< rotor forces (nu)
inline constexpr int kDisturbances = 3;  ///< wind acceleration in x, y, z (nd)
inline constexpr int kAugmented = kStates + kDisturbances;  ///< observer state [s; d]

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;

using PlantState = Eigen::Matrix<double, kPlantStates, 1>;
using PlantStateMatrix = Eigen::Matrix<double, kPlantStates, kPlantStates>;
using PlantInputMatrix = Eigen::Matrix<double, kPlantStates, kInputs>;

using StateVector = Eigen::Matrix<double, kStates, 1>;
using InputVector = Eigen::Matrix<double, kInputs, 1>;
using DisturbanceVector = Eigen::Matrix<double, kDisturbances, 1>;
using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
using InputMatrix = Eigen::Matrix<double, kStates, kInputs>;            ///< B
using DisturbanceMatrix = Eigen::Matrix<double, kStates, kDisturbances>; ///< B_d
using InputWeightMatrix = Eigen::Matrix<double, kInputs, kInputs>;       ///< R
using GainMatrix = Eigen::Matrix<double, kInputs, kStates>;              ///< K (u = -K e)

using AugmentedVector = Eigen::Matrix<double, kAugmented, 1>;
using AugmentedMatrix = Eigen::Matrix<double, kAugmented, kAugmented>;
using ObserverGainMatrix = Eigen::Matrix<double, kAugmented, kStates>;  ///< L (13 x 10)

/// Indices into the 12-state plant vector.
namespace plant_index {
inline constexpr int kX = 0, kY = 1, kZ = 2, kVx = 3, kVy = 4, kVz = 5;
inline constexpr int kPhi = 6, kTheta = 7, kPsi = 8, kP = 9, kQ = 10, kR = 11;
}  // namespace plant_index

/// Indices into the 10-state controller vector.
namespace state_index {
inline constexpr int kX = 0, kY = 1, kZ = 2, kVx = 3, kVy = 4, kVz = 5;
inline constexpr int kPhi = 6, kTheta = 7, kPhiDot = 8, kThetaDot = 9;
}  // namespace state_index

}  // namespace quadmpc
