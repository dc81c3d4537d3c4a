#pragma once
// Offset-free target selector (docs/model.md): the steady state (x_r, u_r) that
// holds the tracked position H x_r = r against the estimated disturbance d_hat,
//   min u_r'u_r  s.t.  (I - A) x_r - B u_r = B_d d_hat,  H x_r = r,  E u_r = 0,
//                      x_lb <= x_r <= x_ub,  u_lb <= u_r <= u_ub,
// with H = [I3 0] (position; for the full model also the yaw, H x_r = [r; goal.yaw]) and E
// optional input equalities (zero yaw torque). Templates on the model's state count NX. When that has
// no solution (wind too strong for the tilt bound, r outside the state bounds), a best-effort
// target is chosen instead (see TargetSelector::select).
// Both problems are solved generically by DenseQpSolver; nothing here assumes the hover
// structure (the tests check the closed form theta_r = -a_x/g, phi_r = a_y/g, u_i = -m a_z/4).
#include <limits>
#include <string_view>

#include <Eigen/Core>

#include "quadmpc/common/types.hpp"
#include "quadmpc/target/dense_qp.hpp"

namespace quadmpc::target {

/// The discrete controller model s+ = A s + B u + B_d d the target must be a steady state of.
template <int NX>
struct BasicSteadyStateModel {
  QUADMPC_MODEL_TYPES(NX);
  StateMatrix A = StateMatrix::Identity();
  InputMatrix B = InputMatrix::Zero();
  DisturbanceMatrix Bd = DisturbanceMatrix::Zero();
};
using SteadyStateModel = BasicSteadyStateModel<kStates>;

/// Box bounds on the target (+-infinity where absent). Units: the model's state and input.
template <int NX>
struct BasicTargetBounds {
  QUADMPC_MODEL_TYPES(NX);
  StateVector x_lb = StateVector::Constant(-std::numeric_limits<double>::infinity());
  StateVector x_ub = StateVector::Constant(std::numeric_limits<double>::infinity());
  InputVector u_lb = InputVector::Constant(-std::numeric_limits<double>::infinity());
  InputVector u_ub = InputVector::Constant(std::numeric_limits<double>::infinity());
};
using TargetBounds = BasicTargetBounds<kStates>;

enum class TargetStatus {
  kExact,       ///< all equalities hold: an offset-free steady state at r
  kBestEffort,  ///< no exact target: a steady state for the nearest disturbance the bounds can
                ///< hold, at the nearest reachable position
  kHover,       ///< even that failed: hover at r (zero input deviation, zero velocities, tilts)
};
std::string_view to_string(TargetStatus status);

template <int NX>
struct BasicTargetResult {
  QUADMPC_MODEL_TYPES(NX);
  StateVector x_r = StateVector::Zero();
  InputVector u_r = InputVector::Zero();
  bool exact = false;                  ///< status == kExact
  double steady_state_residual = 0.0;  ///< |(I - A) x_r - B u_r - B_d d_hat|_inf
  double tracking_error = 0.0;         ///< |H x_r - r|_2 [m]
  double yaw_error = 0.0;              ///< |psi_r - yaw| [rad] (full model; 0 for paper)
  /// d_hat minus the disturbance the target actually holds against [m/s^2] (zero when exact).
  DisturbanceVector unmet_disturbance = DisturbanceVector::Zero();
  TargetStatus status = TargetStatus::kHover;
  QpStatus qp_status = QpStatus::kInvalid;  ///< of the last QP solved
  int qp_iterations = 0;                    ///< total over the QPs solved
};
using TargetResult = BasicTargetResult<kStates>;

struct TargetSelectorSettings {
  /// Best-effort problem: weight on |d_held - d_hat|^2 [(m/s^2)^-2] against |H x - r|^2 [m^-2];
  /// large, so the disturbance is cancelled as far as the bounds allow.
  double disturbance_weight = 1e4;
  double input_weight = 1e-6;  ///< best-effort problem: small weight on u'u [N^-2]
  DenseQpSettings qp;
};

/// Solves the target problem with a preallocated DenseQpSolver (select() does not allocate).
template <int NX>
class BasicTargetSelector {
 public:
  QUADMPC_MODEL_TYPES(NX);
  using SteadyStateModel = BasicSteadyStateModel<NX>;
  using TargetBounds = BasicTargetBounds<NX>;
  using Result = BasicTargetResult<NX>;
  static constexpr int kMaxInputEqualities = kInputs;
  using InputEqualityMatrix = Eigen::Matrix<double, Eigen::Dynamic, kInputs, Eigen::RowMajor,
                                            kMaxInputEqualities, kInputs>;

  explicit BasicTargetSelector(const TargetSelectorSettings& settings = {});

  /// Sets the model, bounds and input equality rows E (k x 4, k <= 4; 0 rows for none), e.g.
  /// the yaw-torque row [1, -1, 1, -1]. Throws std::invalid_argument on a bad shape, NaN, or
  /// a lower bound above its upper bound.
  void configure(const SteadyStateModel& model, const TargetBounds& bounds,
                 const Eigen::Ref<const Eigen::MatrixXd>& input_equality);

  /// Target for the position reference r_W [m] and disturbance estimate d_hat [m/s^2] (and, for
  /// the full model, the yaw reference yaw [rad]; the paper model has no yaw state).
  /// 1. exact: the problem above (status kExact);
  /// 2. if that QP is not solved: min w |d_held - d_hat|^2 + |H x_r - r|^2 + eps u_r'u_r
  ///    s.t. (I - A) x_r - B u_r = B_d d_held, E u_r = 0, bounds (kBestEffort): an exact steady
  ///    state for the nearest disturbance that can be held (e.g. pitch at its bound against too
  ///    strong a wind), at the reachable position nearest r;
  /// 3. if that fails too: hover at r, zero input (kHover).
  Result select(const Vector3& r_W, const DisturbanceVector& d_hat, double yaw = 0.0);

  bool configured() const { return configured_; }

 private:
  static constexpr int kPositions = 3;  // H = [I3 0 ...]: x, y, z are tracked
  static constexpr bool kTracksYaw = NX == kFullStates;  // and psi, in the full model
  static constexpr int kTracked = kPositions + (kTracksYaw ? 1 : 0);
  static constexpr int kVars = kStates + kInputs;                          // z = [x_r; u_r]
  static constexpr int kMaxEq = kStates + kTracked + kMaxInputEqualities;  // 17 rows (paper)
  using VarMatrix = Eigen::Matrix<double, kVars, kVars>;
  using VarVector = Eigen::Matrix<double, kVars, 1>;
  using EqMatrix = Eigen::Matrix<double, Eigen::Dynamic, kVars, Eigen::ColMajor, kMaxEq, kVars>;
  using EqVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxEq, 1>;
  using SteadyMatrix = Eigen::Matrix<double, kStates, kVars>;  // [I - A, -B]

  void finish(const Vector3& r_W, const DisturbanceVector& d_hat, double yaw, Result& result) const;

  TargetSelectorSettings settings_;
  bool configured_ = false;
  SteadyStateModel model_;
  int num_input_eq_ = 0;
  SteadyMatrix steady_;  // [I - A, -B]
  // Exact problem.
  VarMatrix H_exact_;
  VarVector f_exact_;
  EqMatrix A_exact_;
  EqVector b_exact_;
  // Best-effort problem, z = [x_r; u_r; d_held].
  static constexpr int kBestVars = kVars + kDisturbances;
  static constexpr int kMaxBestEq = kStates + kMaxInputEqualities;
  using BestMatrix = Eigen::Matrix<double, kBestVars, kBestVars>;
  using BestVector = Eigen::Matrix<double, kBestVars, 1>;
  using BestEqMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, kBestVars, Eigen::ColMajor, kMaxBestEq, kBestVars>;
  using BestEqVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxBestEq, 1>;
  BestMatrix H_best_;
  BestVector f_best_;
  BestEqMatrix A_best_;
  BestEqVector b_best_;
  BestVector lb_best_, ub_best_;
  VarVector lb_, ub_;
  DenseQpSolver solver_;
};
using TargetSelector = BasicTargetSelector<kStates>;

}  // namespace quadmpc::target
