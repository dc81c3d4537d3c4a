#include "quadmpc/observer/kalman.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "quadmpc/design/rank.hpp"
#include "quadmpc/design/riccati.hpp"

namespace quadmpc::observer {

ProcessCovariance process_covariance(const KalmanConfig& k, double dt) {
  ProcessCovariance W = ProcessCovariance::Zero();
  W.diagonal().head<3>().setConstant(k.position_std * k.position_std);
  W.diagonal().segment<kStates - 3>(3).setConstant(k.state_std * k.state_std);
  W.diagonal().tail<kDisturbances>().setConstant(k.wind_rate * k.wind_rate * dt);
  return W;
}

MeasurementCovariance measurement_covariance(double position_std, double other_std) {
  const double p = std::max(position_std, kMeasurementStdFloor), o = std::max(other_std, kMeasurementStdFloor);
  MeasurementCovariance V = MeasurementCovariance::Zero();
  V.diagonal().head<3>().setConstant(p * p);
  V.diagonal().tail<kStates - 3>().setConstant(o * o);
  return V;
}

ObserverDesign design_kalman(const model::DiscreteModel& m, const ProcessCovariance& W,
                             const MeasurementCovariance& V) {
  ObserverDesign d;
  const AugmentedModel a = augment(m);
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
  const Eigen::EigenSolver<AugmentedMatrix> es(closed);
  d.achieved.assign(es.eigenvalues().data(), es.eigenvalues().data() + kAugmented);
  std::sort(d.achieved.begin(), d.achieved.end(),
            [](const auto& x, const auto& y) { return std::abs(x) > std::abs(y); });
  d.max_eigenvalue_error = 0.0;  // nothing was requested
  d.ok = true;
  for (const auto& z : d.achieved)
    if (!(std::abs(z) < 1.0)) d.ok = false, d.error = "filter pole outside the unit circle";
  return d;
}

ProcessCovariance corrected_covariance(const ProcessCovariance& P, const MeasurementCovariance& V) {
  const Eigen::Matrix<double, kStates, kAugmented> C = Eigen::Matrix<double, kStates, kAugmented>::Identity();
  const MeasurementCovariance S = C * P * C.transpose() + V;
  const Eigen::Matrix<double, kAugmented, kStates> M = P * C.transpose() * S.inverse();
  const ProcessCovariance Pc = P - M * C * P;
  return 0.5 * (Pc + Pc.transpose());
}

KalmanFilter::KalmanFilter(const AugmentedModel& model, const ProcessCovariance& W, const MeasurementCovariance& V,
                           double initial_wind_std)
    : model_(model), W_(W), V_(V), initial_wind_var_(initial_wind_std * initial_wind_std) {}

void KalmanFilter::reset(const StateVector& y0) {
  z_.head<kStates>() = y0;
  z_.tail<kDisturbances>().setZero();
  P_.setZero();
  P_.topLeftCorner<kStates, kStates>() = V_;
  P_.bottomRightCorner<kDisturbances, kDisturbances>().diagonal().setConstant(initial_wind_var_);
  K_.setZero();
}

void KalmanFilter::update(const InputVector& u_prev, const StateVector& y) {
  const AugmentedVector predicted = model_.A * z_ + model_.B * u_prev;
  const ProcessCovariance P_pred = model_.A * P_ * model_.A.transpose() + W_;
  const ObserverGainMatrix PCt = P_pred * model_.C.transpose();
  const MeasurementCovariance S = model_.C * PCt + V_;
  K_ = S.llt().solve(PCt.transpose()).transpose();
  z_ = predicted + K_ * (y - model_.C * predicted);
  const ProcessCovariance I_KC = ProcessCovariance::Identity() - K_ * model_.C;
  P_ = I_KC * P_pred * I_KC.transpose() + K_ * V_ * K_.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

}  // namespace quadmpc::observer
