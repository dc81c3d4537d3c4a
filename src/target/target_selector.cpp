#include "quadmpc/target/target_selector.hpp"

#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadmpc::target {

std::string_view to_string(TargetStatus status) {
  switch (status) {
    case TargetStatus::kExact: return "exact";
    case TargetStatus::kBestEffort: return "best_effort";
    case TargetStatus::kHover: return "hover";
  }
  return "unknown";
}

template <int NX>
BasicTargetSelector<NX>::BasicTargetSelector(const TargetSelectorSettings& settings)
    : settings_(settings), solver_(settings.qp) {}

template <int NX>
void BasicTargetSelector<NX>::configure(const SteadyStateModel& model, const TargetBounds& bounds,
                               const Eigen::Ref<const Eigen::MatrixXd>& input_equality) {
  if (input_equality.rows() > kMaxInputEqualities ||
      (input_equality.rows() > 0 && input_equality.cols() != kInputs)) {
    throw std::invalid_argument("TargetSelector: input equality must be k x " +
                                std::to_string(kInputs) + " with k <= " +
                                std::to_string(kMaxInputEqualities) + ", got " +
                                std::to_string(input_equality.rows()) + " x " +
                                std::to_string(input_equality.cols()));
  }
  if (!model.A.allFinite() || !model.B.allFinite() || !model.Bd.allFinite() ||
      !input_equality.allFinite()) {
    throw std::invalid_argument("TargetSelector: model or input equality has non-finite entries");
  }
  lb_ << bounds.x_lb, bounds.u_lb;
  ub_ << bounds.x_ub, bounds.u_ub;
  for (int i = 0; i < kVars; ++i) {
    if (std::isnan(lb_(i)) || std::isnan(ub_(i)) || lb_(i) > ub_(i)) {
      throw std::invalid_argument("TargetSelector: bound " + std::to_string(i) +
                                  " has lower " + std::to_string(lb_(i)) + " above upper " +
                                  std::to_string(ub_(i)) + " (or NaN)");
    }
  }
  model_ = model;
  num_input_eq_ = static_cast<int>(input_equality.rows());
  steady_.template leftCols<kStates>() = StateMatrix::Identity() - model.A;
  steady_.template rightCols<kInputs>() = -model.B;

  // Exact: min u'u s.t. [I-A, -B; H, 0; 0, E] z = [B_d d; r; 0].
  H_exact_.setZero();
  H_exact_.template bottomRightCorner<kInputs, kInputs>() = 2.0 * InputWeightMatrix::Identity();
  f_exact_.setZero();
  const int m_exact = kStates + kTracked + num_input_eq_;
  A_exact_.setZero(m_exact, kVars);
  A_exact_.template topRows<kStates>() = steady_;
  A_exact_.template block<kPositions, kPositions>(kStates, 0).setIdentity();
  if constexpr (kTracksYaw) A_exact_(kStates + kPositions, state_index::kPsi) = 1.0;
  if (num_input_eq_ > 0) {
    A_exact_.block(kStates + kTracked, kStates, num_input_eq_, kInputs) = input_equality;
  }
  b_exact_.setZero(m_exact);

  // Best effort: min w |d_held - d_hat|^2 + |H x - r|^2 + eps u'u
  //   s.t. [I-A, -B, -B_d] [x; u; d_held] = 0, [0, E, 0] [x; u; d_held] = 0, bounds.
  H_best_.setZero();
  H_best_.template topLeftCorner<kPositions, kPositions>() = 2.0 * Matrix3::Identity();
  if constexpr (kTracksYaw) H_best_(state_index::kPsi, state_index::kPsi) = 2.0;  // as a position
  H_best_.template block<kInputs, kInputs>(kStates, kStates) =
      2.0 * settings_.input_weight * InputWeightMatrix::Identity();
  H_best_.template bottomRightCorner<kDisturbances, kDisturbances>() =
      2.0 * settings_.disturbance_weight * Matrix3::Identity();
  f_best_.setZero();
  const int m_best = kStates + num_input_eq_;
  A_best_.setZero(m_best, kBestVars);
  A_best_.template block<kStates, kVars>(0, 0) = steady_;
  A_best_.template block<kStates, kDisturbances>(0, kVars) = -model.Bd;
  if (num_input_eq_ > 0) A_best_.block(kStates, kStates, num_input_eq_, kInputs) = input_equality;
  b_best_.setZero(m_best);
  lb_best_ << lb_, DisturbanceVector::Constant(-std::numeric_limits<double>::infinity());
  ub_best_ << ub_, DisturbanceVector::Constant(std::numeric_limits<double>::infinity());
  configured_ = true;
}

template <int NX>
void BasicTargetSelector<NX>::finish(const Vector3& r_W, const DisturbanceVector& d_hat, double yaw,
                                     Result& result) const {
  result.exact = result.status == TargetStatus::kExact;
  const StateVector ss = steady_.template leftCols<kStates>() * result.x_r +
                         steady_.template rightCols<kInputs>() * result.u_r - model_.Bd * d_hat;
  result.steady_state_residual = ss.cwiseAbs().maxCoeff();
  result.tracking_error = (result.x_r.template head<kPositions>() - r_W).norm();
  if constexpr (kTracksYaw) result.yaw_error = std::abs(result.x_r(state_index::kPsi) - yaw);
}

template <int NX>
typename BasicTargetSelector<NX>::Result BasicTargetSelector<NX>::select(const Vector3& r_W,
                                                                         const DisturbanceVector& d_hat,
                                                                         double yaw) {
  assert(configured_ && "TargetSelector::select before configure");
  Result result;

  // 1. Exact offset-free target.
  b_exact_.template head<kStates>() = model_.Bd * d_hat;
  b_exact_.template segment<kPositions>(kStates) = r_W;
  if constexpr (kTracksYaw) b_exact_(kStates + kPositions) = yaw;
  const DenseQpResult& exact = solver_.solve(H_exact_, f_exact_, A_exact_, b_exact_, lb_, ub_);
  result.qp_status = exact.status;
  result.qp_iterations = exact.iterations;
  if (exact.ok()) {
    result.x_r = exact.z.template head<kStates>();
    result.u_r = exact.z.template tail<kInputs>();
    result.status = TargetStatus::kExact;
    finish(r_W, d_hat, yaw, result);
    return result;
  }

  // 2. Best effort: the nearest disturbance that can be held, at the nearest position.
  f_best_.template head<kPositions>() = -2.0 * r_W;
  if constexpr (kTracksYaw) f_best_(state_index::kPsi) = -2.0 * yaw;
  f_best_.template tail<kDisturbances>() = -2.0 * settings_.disturbance_weight * d_hat;
  const DenseQpResult& best =
      solver_.solve(H_best_, f_best_, A_best_, b_best_, lb_best_, ub_best_);
  result.qp_status = best.status;
  result.qp_iterations += best.iterations;
  if (best.ok()) {
    result.x_r = best.z.template head<kStates>();
    result.u_r = best.z.template segment<kInputs>(kStates);
    result.unmet_disturbance = d_hat - best.z.template tail<kDisturbances>();
    result.status = TargetStatus::kBestEffort;
    finish(r_W, d_hat, yaw, result);
    return result;
  }

  // 3. Hover at r.
  result.x_r.setZero();
  result.x_r.template head<kPositions>() = r_W;
  if constexpr (kTracksYaw) result.x_r(state_index::kPsi) = yaw;
  result.u_r.setZero();
  result.unmet_disturbance = d_hat;
  result.status = TargetStatus::kHover;
  finish(r_W, d_hat, yaw, result);
  return result;
}

template class BasicTargetSelector<kPaperStates>;
template class BasicTargetSelector<kFullStates>;

}  // namespace quadmpc::target
