#pragma once
// The steady-state Kalman filter of the augmented model (state + wind), as an observer gain
// (observer.design: kalman). Its covariance P (of the predicted error) is the stabilising solution
// of the filter Riccati equation
//   P = A P A' - A P C' (C P C' + V)^-1 C P A' + W,
// the control DARE of the dual pair (A', C'), solved by SLICOT SB02OD (design/riccati.hpp). The
// predictor gain is L = A P C' (C P C' + V)^-1, so eig(A - L C) are the filter's poles; the loop
// runs it in the current-estimate form with L_f = A^-1 L = P C' (C P C' + V)^-1 (luenberger.hpp).
#include <Eigen/Core>

#include "quadmpc/model/linear_model.hpp"
#include "quadmpc/observer/luenberger.hpp"
#include "quadmpc/observer/observer_config.hpp"

namespace quadmpc::observer {

template <int NX> using ProcessCovarianceN = AugmentedMatrixN<NX>;     ///< W, per control period
template <int NX> using MeasurementCovarianceN = StateMatrixN<NX>;     ///< V
using ProcessCovariance = ProcessCovarianceN<kStates>;
using MeasurementCovariance = MeasurementCovarianceN<kStates>;

/// Measurement noise std used for a measured state whose configured noise is 0, so V stays
/// positive definite [SI unit of each state].
inline constexpr double kMeasurementStdFloor = 1e-4;

/// W = diag(position_std^2 (x, y, z), state_std^2 (the other NX - 3), wind_rate^2 dt (3 entries)):
/// independent per-step noise on each model state and a random walk of the wind over one period
/// dt [s].
template <int NX = kStates>
ProcessCovarianceN<NX> process_covariance(const KalmanConfig& k, double dt);

/// V = diag(position_std^2 (x, y, z), other_std^2 (the other 7)), each std at least
/// kMeasurementStdFloor.
template <int NX = kStates>
MeasurementCovarianceN<NX> measurement_covariance(double position_std, double other_std);

/// The Kalman gain of the augmented model of m with covariances W, V (ObserverDesign::L is the
/// predictor-form L; `achieved` holds eig(A_aug - L C_aug)). Failures are ok = false, never thrown.
template <int NX>
BasicObserverDesign<NX> design_kalman(const model::BasicDiscreteModel<NX>& m, const ProcessCovarianceN<NX>& W,
                                      const MeasurementCovarianceN<NX>& V);

/// The error covariance of the filter in its current-estimate form (after the correction):
/// P+ = P - P C' (C P C' + V)^-1 C P, from the design's predicted-error covariance P.
template <int NX>
ProcessCovarianceN<NX> corrected_covariance(const ProcessCovarianceN<NX>& P, const MeasurementCovarianceN<NX>& V);

/// The Kalman filter of the augmented model with a gain computed at every step
/// (observer.kalman.gain: time_varying), in the same current-estimate form as the observer:
///   predict  z- = A z + B u_{k-1},  P- = A P A' + W
///   correct  K = P- C' (C P- C' + V)^-1,  z = z- + K (y_k - C z-),
///            P = (I - K C) P- (I - K C)' + K V K'   (Joseph form: stays symmetric PSD)
/// from z_0 = [y_0; 0] with P_0 = blockdiag(V, initial_wind_std^2 I3): the first measurement as
/// the state estimate, with its own noise as the error covariance, and a zero wind estimate.
/// Its gain tends to the steady-state one (design_kalman) as P tends to corrected_covariance of the
/// filter Riccati equation's solution. Fixed-size storage: no heap allocation per step.
template <int NX>
class BasicKalmanFilter {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using ProcessCovariance = ProcessCovarianceN<NX>;
  using MeasurementCovariance = MeasurementCovarianceN<NX>;
  BasicKalmanFilter(const BasicAugmentedModel<NX>& model, const ProcessCovariance& W, const MeasurementCovariance& V,
                    double initial_wind_std);
  void reset(const StateVector& y0);
  void update(const InputVector& u_prev, const StateVector& y);
  StateVector state() const { return z_.template head<kStates>(); }
  DisturbanceVector disturbance() const { return z_.template tail<kDisturbances>(); }
  /// The error covariance after the last correction.
  const ProcessCovariance& covariance() const { return P_; }
  /// The gain of the last correction (zero before the first update).
  const ObserverGainMatrix& gain() const { return K_; }

 private:
  BasicAugmentedModel<NX> model_;
  ProcessCovariance W_;
  MeasurementCovariance V_;
  double initial_wind_var_;
  AugmentedVector z_ = AugmentedVector::Zero();
  ProcessCovariance P_ = ProcessCovariance::Zero();
  ObserverGainMatrix K_ = ObserverGainMatrix::Zero();
};
using KalmanFilter = BasicKalmanFilter<kStates>;

}  // namespace quadmpc::observer
