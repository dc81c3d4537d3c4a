#include "quadmpc/observer/kalman.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "quadmpc/design/rank.hpp"
#include "quadmpc/design/riccati.hpp"
#include "quadmpc/design/spectrum.hpp"

namespace quadmpc::observer {

template <int NX>
ProcessCovarianceN<NX> process_covariance(const KalmanConfig& k, double dt) {
  QUADMPC_MODEL_TYPES(NX);
  using ProcessCovariance = ProcessCovarianceN<NX>;
  ProcessCovariance W = ProcessCovariance::Zero();
  W.diagonal().template head<3>().setConstant(k.position_std * k.position_std);
  W.diagonal().template segment<kStates - 3>(3).setConstant(k.state_std * k.state_std);
  W.diagonal().template tail<kDisturbances>().setConstant(k.wind_rate * k.wind_rate * dt);
  return W;
}

template <int NX>
MeasurementCovarianceN<NX> measurement_covariance(double position_std, double other_std) {
  QUADMPC_MODEL_TYPES(NX);
  using MeasurementCovariance = MeasurementCovarianceN<NX>;
  const double p = std::max(position_std, kMeasurementStdFloor), o = std::max(other_std, kMeasurementStdFloor);
  MeasurementCovariance V = MeasurementCovariance::Zero();
  V.diagonal().template head<3>().setConstant(p * p);
  V.diagonal().template tail<kStates - 3>().setConstant(o * o);
  return V;
}

template <int NX>
BasicObserverDesign<NX> design_kalman(const model::BasicDiscreteModel<NX>& m, const ProcessCovarianceN<NX>& W,
                                      const MeasurementCovarianceN<NX>& V) {
  QUADMPC_MODEL_TYPES(NX);
  BasicObserverDesign<NX> d;
  const BasicAugmentedModel<NX> a = augment(m);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(kStates, kStates);
  d.observability_rank = design::observability_rank(m.A, C);
  d.hautus_rank = design::hautus_observability_rank(m.A, m.Bd, C, Eigen::MatrixXd::Zero(kStates, kDisturbances));
  // The filter Riccati equation is the control DARE of the dual pair: A -> A', B -> C'.
  const design::DareResultXd dual = design::solve_dare(Eigen::MatrixXd(a.A.transpose()), Eigen::MatrixXd(a.C.transpose()),
                                                       Eigen::MatrixXd(W), Eigen::MatrixXd(V));
  if (!dual.ok) {
    d.error = "filter Riccati equation: " + dual.error;
    return d;
  }
  d.error_covariance = dual.P;
  d.L = dual.K.transpose();  // K = (V + C P C')^-1 C P A'  =>  L = A P C' (C P C' + V)^-1 = K'
  const AugmentedMatrix closed = a.A - d.L * a.C;
  d.achieved = design::eigenvalues(closed);
  std::sort(d.achieved.begin(), d.achieved.end(),
            [](const auto& x, const auto& y) { return std::abs(x) > std::abs(y); });
  d.max_eigenvalue_error = 0.0;  // nothing was requested
  d.ok = true;
  for (const auto& z : d.achieved)
    if (!(std::abs(z) < 1.0)) d.ok = false, d.error = "filter pole outside the unit circle";
  return d;
}

template <int NX>
ProcessCovarianceN<NX> corrected_covariance(const ProcessCovarianceN<NX>& P, const MeasurementCovarianceN<NX>& V) {
  QUADMPC_MODEL_TYPES(NX);
  using ProcessCovariance = ProcessCovarianceN<NX>;
  using MeasurementCovariance = MeasurementCovarianceN<NX>;
  const Eigen::Matrix<double, kStates, kAugmented> C = Eigen::Matrix<double, kStates, kAugmented>::Identity();
  const MeasurementCovariance S = C * P * C.transpose() + V;
  const Eigen::Matrix<double, kAugmented, kStates> M = P * C.transpose() * S.inverse();
  const ProcessCovariance Pc = P - M * C * P;
  return 0.5 * (Pc + Pc.transpose());
}

template <int NX>
BasicKalmanFilter<NX>::BasicKalmanFilter(const BasicAugmentedModel<NX>& model, const ProcessCovariance& W,
                                         const MeasurementCovariance& V, double initial_wind_std)
    : model_(model), W_(W), V_(V), initial_wind_var_(initial_wind_std * initial_wind_std) {}

template <int NX>
void BasicKalmanFilter<NX>::reset(const StateVector& y0) {
  z_.template head<kStates>() = y0;
  z_.template tail<kDisturbances>().setZero();
  P_.setZero();
  P_.template topLeftCorner<kStates, kStates>() = V_;
  P_.template bottomRightCorner<kDisturbances, kDisturbances>().diagonal().setConstant(initial_wind_var_);
  K_.setZero();
}

template <int NX>
void BasicKalmanFilter<NX>::update(const InputVector& u_prev, const StateVector& y) {
  const AugmentedVector predicted = model_.predict(z_, u_prev);
  const ProcessCovariance P_pred = model_.A * P_ * model_.A.transpose() + W_;
  const ObserverGainMatrix PCt = P_pred * model_.C.transpose();
  const MeasurementCovariance S = model_.C * PCt + V_;
  K_ = S.llt().solve(PCt.transpose()).transpose();
  z_ = predicted + K_ * (y - model_.C * predicted);
  const ProcessCovariance I_KC = ProcessCovariance::Identity() - K_ * model_.C;
  P_ = I_KC * P_pred * I_KC.transpose() + K_ * V_ * K_.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

#define QUADMPC_KALMAN_INSTANTIATE(NX)                                                              \
  template ProcessCovarianceN<NX> process_covariance<NX>(const KalmanConfig&, double);              \
  template MeasurementCovarianceN<NX> measurement_covariance<NX>(double, double);                   \
  template BasicObserverDesign<NX> design_kalman(const model::BasicDiscreteModel<NX>&,              \
                                                 const ProcessCovarianceN<NX>&,                     \
                                                 const MeasurementCovarianceN<NX>&);                \
  template ProcessCovarianceN<NX> corrected_covariance(const ProcessCovarianceN<NX>&,               \
                                                       const MeasurementCovarianceN<NX>&);          \
  template class BasicKalmanFilter<NX>;
QUADMPC_KALMAN_INSTANTIATE(kPaperStates)
QUADMPC_KALMAN_INSTANTIATE(kFullStates)
#undef QUADMPC_KALMAN_INSTANTIATE

}  // namespace quadmpc::observer
