#pragma once
// Luenberger observer of the 10 model states and the 3-axis wind on the augmented model
// (docs/model.md):
//   [s; d]+ = A_aug [s; d] + B_aug u + L (y - C_aug [s; d]),
//   A_aug = [[A, B_d], [0, I3]], B_aug = [B; 0], C_aug = [I10, 0] (C = I, C_d = 0).
// The paper writes the predictor form; we run the same observer in its current-estimate form so
// that the measurement of step k is used at step k:
//   predict  z- = A_aug z + B_aug u_{k-1},   correct  z = z- + L_f (y_k - C_aug z-),
// with L_f = A_aug^-1 L. Its error obeys e_k = (I - L_f C_aug) A_aug e_{k-1}, whose eigenvalues
// are those of A_aug (I - L_f C_aug) = A_aug - L C_aug: exactly the placed ones.
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "quadmpc/common/types.hpp"
#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/observer/observer_config.hpp"

namespace quadmpc::observer {

template <int NX>
struct BasicAugmentedModel {
  AugmentedMatrixN<NX> A;
  Eigen::Matrix<double, NX + kDisturbances, kInputs> B;
  Eigen::Matrix<double, NX, NX + kDisturbances> C;
  /// The state prediction s+ = f(s, u, d) when it is not the linear A s + B u + B_d d: the
  /// nonlinear MPC's observer predicts with the nonlinear model (docs/model.md, "Nonlinear MPC")
  /// and corrects with the gain designed on the linear one. Empty: linear.
  std::function<StateVectorN<NX>(const StateVectorN<NX>&, const InputVector&, const DisturbanceVector&)> predict_state;

  /// z- = A z + B u, or [predict_state(s, u, d); d] (the wind is a random walk).
  AugmentedVectorN<NX> predict(const AugmentedVectorN<NX>& z, const InputVector& u) const {
    if (!predict_state) return A * z + B * u;
    AugmentedVectorN<NX> out;
    out.template head<NX>() = predict_state(z.template head<NX>(), u, z.template tail<kDisturbances>());
    out.template tail<kDisturbances>() = z.template tail<kDisturbances>();
    return out;
  }
};
using AugmentedModel = BasicAugmentedModel<kStates>;
template <int NX>
BasicAugmentedModel<NX> augment(const model::BasicDiscreteModel<NX>& m);

/// The full model's observer has two more modes than the paper's 13 (observer.eigenvalues):
/// psi and r get these eigenvalues, those of the paper's phi and phidot modes (0.3, 0.6).
inline constexpr double kYawObserverEigenvalues[2] = {0.3, 0.6};
/// The nx + 3 eigenvalues of the NX-state observer: the 13 configured ones, then (full model)
/// kYawObserverEigenvalues.
template <int NX>
std::vector<std::complex<double>> observer_eigenvalues(const std::vector<std::complex<double>>& configured) {
  std::vector<std::complex<double>> all = configured;
  if constexpr (NX == kFullStates) all.insert(all.end(), std::begin(kYawObserverEigenvalues), std::end(kYawObserverEigenvalues));
  return all;
}

/// Gain design by pole placement of A_aug - L C_aug at the requested eigenvalues.
///  - kPlace: SLICOT SB01BD on the dual system (a general multi-output placement; like the
///    paper's `place`, it picks one of the many gains with this spectrum).
///  - kDecoupled: the gain with per-axis structure L = [A - Lambda; 0 G 0]: the 7 position and
///    attitude errors decay with their own eigenvalue (diagonal Lambda), and each axis' velocity
///    and wind errors form a 2x2 block [[lambda_v, b], [-g, 1]] (b = B_d's velocity entry) whose
///    trace and determinant give two eigenvalues. The wind estimate is then corrected from the
///    velocity innovation alone, so the position noise (0.05 m in the paper, against 0.001 on
///    velocities) does not reach it. The three blocks take the six eigenvalues of largest
///    modulus (complex pairs first; real values paired 1st-3rd, 2nd-4th, 5th-6th so repeated
///    values give x and y the same dynamics); the other seven, which must be real, go to
///    x, y, z, phi, theta, phidot, thetadot in the order given (the full model's psi and r
///    take kYawObserverEigenvalues).
template <int NX>
struct BasicObserverDesign {
  QUADMPC_MODEL_TYPES(NX);
  ObserverGainMatrix L = ObserverGainMatrix::Zero();
  std::vector<std::complex<double>> achieved;  ///< eigenvalues of A_aug - L C_aug
  double max_eigenvalue_error = 0.0;           ///< against the requested ones
  int observability_rank = 0;                  ///< rank of (A, C) observability matrix
  int hautus_rank = 0;                         ///< rank [[I - A, -B_d], [C, C_d]] (13 wanted)
  AugmentedMatrix error_covariance = AugmentedMatrix::Zero();  ///< kalman: P of the predicted error
  bool ok = false;
  std::string error;
};
using ObserverDesign = BasicObserverDesign<kStates>;
template <int NX>
BasicObserverDesign<NX> design_observer(const model::BasicDiscreteModel<NX>& m,
                               const std::vector<std::complex<double>>& eigenvalues,
                               ObserverDesignMethod method = ObserverDesignMethod::kPlace);

template <int NX>
class BasicLuenbergerObserver {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using AugmentedModel = BasicAugmentedModel<NX>;
  BasicLuenbergerObserver(const AugmentedModel& model, const ObserverGainMatrix& L);
  /// Starts from the first measurement with a zero disturbance estimate.
  void reset(const StateVector& y0);
  /// Predicts with the input applied over the last period (deviation) and corrects with the
  /// measurement y of this step.
  void update(const InputVector& u_prev, const StateVector& y);
  /// The current-form gain L_f = A_aug^-1 L.
  const ObserverGainMatrix& filter_gain() const { return Lf_; }
  StateVector state() const { return z_.template head<kStates>(); }
  DisturbanceVector disturbance() const { return z_.template tail<kDisturbances>(); }
  const AugmentedVector& augmented() const { return z_; }

 private:
  AugmentedModel model_;
  ObserverGainMatrix Lf_;
  AugmentedVector z_ = AugmentedVector::Zero();
};
using LuenbergerObserver = BasicLuenbergerObserver<kStates>;

}  // namespace quadmpc::observer
