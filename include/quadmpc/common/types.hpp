#pragma once
// Eigen aliases shared by every component, defined once.
//
// Plant (simulation truth), 12 states, world frame W, body frame B:
//   [p_W (3) m, v_W (3) m/s, eta = (phi, theta, psi) (3) rad, omega_B = (p, q, r) (3) rad/s]
// Controller model (controller.model, docs/model.md), NX states:
//   paper (NX = 10, yaw dropped, paper Sec. II): s = [x, y, z, vx, vy, vz, phi, theta, phidot, thetadot]
//   full  (NX = 12): the same ten, then psi [rad] and r [rad/s], so state_index holds for both.
// The components that depend on the model's size are templates on NX (ModelTypes<NX> below),
// instantiated for kPaperStates and kFullStates; the plain aliases are the paper model's.
// Inputs: 4 rotor forces F1..F4 [N] for the plant; the controller uses the deviation
//   u = F - m g / 4 [N].
#include <Eigen/Core>

namespace quadmpc {

inline constexpr int kPlantStates = 12;  ///< nonlinear plant state dimension
inline constexpr int kPaperStates = 10;  ///< controller.model: paper (nx)
inline constexpr int kFullStates = 12;   ///< controller.model: full (nx)
inline constexpr int kStates = kPaperStates;  ///< the paper model's nx (the default model)
inline constexpr int kInputs = 4;        ///< rotor forces (nu)
inline constexpr int kDisturbances = 3;  ///< wind acceleration in x, y, z (nd)
inline constexpr int kAugmented = kStates + kDisturbances;  ///< observer state [s; d] (paper)

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;

using PlantState = Eigen::Matrix<double, kPlantStates, 1>;
using PlantStateMatrix = Eigen::Matrix<double, kPlantStates, kPlantStates>;
using PlantInputMatrix = Eigen::Matrix<double, kPlantStates, kInputs>;

using InputVector = Eigen::Matrix<double, kInputs, 1>;
using DisturbanceVector = Eigen::Matrix<double, kDisturbances, 1>;
using InputWeightMatrix = Eigen::Matrix<double, kInputs, kInputs>;       ///< R

/// The controller model's types by its state count NX (in signatures: NX is deduced from them).
template <int NX> using StateVectorN = Eigen::Matrix<double, NX, 1>;
template <int NX> using StateMatrixN = Eigen::Matrix<double, NX, NX>;
template <int NX> using InputMatrixN = Eigen::Matrix<double, NX, kInputs>;             ///< B
template <int NX> using DisturbanceMatrixN = Eigen::Matrix<double, NX, kDisturbances>; ///< B_d
template <int NX> using GainMatrixN = Eigen::Matrix<double, kInputs, NX>;              ///< K (u = -K e)
template <int NX> using AugmentedVectorN = Eigen::Matrix<double, NX + kDisturbances, 1>;
template <int NX> using AugmentedMatrixN = Eigen::Matrix<double, NX + kDisturbances, NX + kDisturbances>;
template <int NX> using ObserverGainMatrixN = Eigen::Matrix<double, NX + kDisturbances, NX>;  ///< L

/// The same names in one place, for the QUADMPC_MODEL_TYPES macro below.
template <int NX>
struct ModelTypes {
  static constexpr int kStates = NX;
  static constexpr int kAugmented = NX + kDisturbances;
  using StateVector = StateVectorN<NX>;
  using StateMatrix = StateMatrixN<NX>;
  using InputMatrix = InputMatrixN<NX>;
  using DisturbanceMatrix = DisturbanceMatrixN<NX>;
  using GainMatrix = GainMatrixN<NX>;
  using AugmentedVector = AugmentedVectorN<NX>;
  using AugmentedMatrix = AugmentedMatrixN<NX>;
  using ObserverGainMatrix = ObserverGainMatrixN<NX>;
};

/// Inside a template on NX: the ModelTypes<NX> names (they shadow the paper aliases below), so
/// that the code reads as it does for one size.
#define QUADMPC_MODEL_TYPES(NX)                                            \
  [[maybe_unused]] static constexpr int kStates = ::quadmpc::ModelTypes<NX>::kStates;       \
  [[maybe_unused]] static constexpr int kAugmented = ::quadmpc::ModelTypes<NX>::kAugmented; \
  using StateVector [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::StateVector;     \
  using StateMatrix [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::StateMatrix;     \
  using InputMatrix [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::InputMatrix;     \
  using DisturbanceMatrix [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::DisturbanceMatrix; \
  using GainMatrix [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::GainMatrix;       \
  using AugmentedVector [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::AugmentedVector; \
  using AugmentedMatrix [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::AugmentedMatrix; \
  using ObserverGainMatrix [[maybe_unused]] = typename ::quadmpc::ModelTypes<NX>::ObserverGainMatrix

// The paper model's (10 states).
using StateVector = ModelTypes<kStates>::StateVector;
using StateMatrix = ModelTypes<kStates>::StateMatrix;
using InputMatrix = ModelTypes<kStates>::InputMatrix;
using DisturbanceMatrix = ModelTypes<kStates>::DisturbanceMatrix;
using GainMatrix = ModelTypes<kStates>::GainMatrix;
using AugmentedVector = ModelTypes<kStates>::AugmentedVector;
using AugmentedMatrix = ModelTypes<kStates>::AugmentedMatrix;
using ObserverGainMatrix = ModelTypes<kStates>::ObserverGainMatrix;  ///< L (13 x 10)

/// Indices into the 12-state plant vector.
namespace plant_index {
inline constexpr int kX = 0, kY = 1, kZ = 2, kVx = 3, kVy = 4, kVz = 5;
inline constexpr int kPhi = 6, kTheta = 7, kPsi = 8, kP = 9, kQ = 10, kR = 11;
}  // namespace plant_index

/// Indices into the controller vector (both models; kPsi and kR only in the full one).
namespace state_index {
inline constexpr int kX = 0, kY = 1, kZ = 2, kVx = 3, kVy = 4, kVz = 5;
inline constexpr int kPhi = 6, kTheta = 7, kPhiDot = 8, kThetaDot = 9;
inline constexpr int kPsi = 10, kR = 11;
}  // namespace state_index

}  // namespace quadmpc
