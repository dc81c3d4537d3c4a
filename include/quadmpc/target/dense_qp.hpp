#pragma once
// A small dense convex QP solver for the target selector (and any other few-variable problem):
//   minimise 1/2 z'Hz + f'z  s.t.  Aeq z = beq,  lb <= z <= ub   (bounds may be +-infinity)
// by a primal-dual interior point method (Mehrotra predictor-corrector, infeasible start) on
// the regularised KKT system, then an active-set polish that solves the KKT equations of the
// identified active set exactly. H need only be positive semidefinite.
// All storage is fixed-capacity (kQpMaxVariables, kQpMaxEqualities): solve() does not allocate.
#include <string_view>

#include <Eigen/Core>
#include <Eigen/LU>

namespace quadmpc::target {

inline constexpr int kQpMaxVariables = 24;   ///< capacity in variables
inline constexpr int kQpMaxEqualities = 24;  ///< capacity in equality rows

using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kQpMaxVariables, 1>;
using QpEqualityVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kQpMaxEqualities, 1>;

/// How the solve ended (an outcome for the caller to handle, never an exception).
enum class QpStatus {
  kSolved,          ///< KKT residuals within tolerance
  kInfeasible,      ///< lb > ub, or a Farkas certificate of primal infeasibility was found
  kIterationLimit,  ///< stopped at max_iterations (z is the last iterate, not trusted)
  kNumerical,       ///< NaN, or the KKT system could not be solved
  kInvalid,         ///< sizes inconsistent, above capacity, or NaN in the data
};
std::string_view to_string(QpStatus status);

struct DenseQpSettings {
  int max_iterations = 80;
  double tolerance = 1e-9;          ///< on scaled primal / dual residuals and mean complementarity
  double regularization = 1e-10;    ///< primal (+) and dual (-) diagonal on the KKT matrix
  int refinement_steps = 3;         ///< iterative refinement against the unregularised system
  bool polish = true;               ///< re-solve the KKT equations of the final active set
  /// Before the interior point method, solve the KKT equations of the previous solve's active
  /// set (same n): accepted only when that point passes the polish's KKT check (then it is the
  /// optimum; iterations = 0), else the interior point method runs as usual.
  bool warm_active_set = true;
  double infeasibility_tolerance = 1e-8;  ///< for the normalised Farkas certificate
};

/// Solution and multipliers, with the KKT convention
///   H z + f - Aeq' y - bound_multipliers = 0,
///   bound_multipliers_i >= 0 at an active lower bound, <= 0 at an active upper bound, 0 else.
struct DenseQpResult {
  QpStatus status = QpStatus::kInvalid;
  int iterations = 0;
  QpVector z;
  QpEqualityVector y;
  QpVector bound_multipliers;
  double objective = 0.0;
  double primal_residual = 0.0;    ///< max(|Aeq z - beq|_inf, bound violation)
  double dual_residual = 0.0;      ///< |H z + f - Aeq' y - bound_multipliers|_inf
  double complementarity = 0.0;    ///< max_i |bound_multipliers_i| * distance to that bound
  bool polished = false;           ///< the polish step was accepted
  bool from_active_set = false;    ///< solved by the previous active set (no IPM iteration)
  bool ok() const { return status == QpStatus::kSolved; }
};

/// Interior-point QP solver with a preallocated workspace (reuse one object across solves).
class DenseQpSolver {
 public:
  explicit DenseQpSolver(const DenseQpSettings& settings = {});

  /// Solves the QP. Sizes: H n x n (symmetric PSD), f n, Aeq m x n (m may be 0), beq m,
  /// lb, ub n, with n <= kQpMaxVariables, m <= kQpMaxEqualities. Infinite bounds are absent;
  /// lb_i == ub_i fixes z_i.
  const DenseQpResult& solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                             const Eigen::Ref<const Eigen::VectorXd>& f,
                             const Eigen::Ref<const Eigen::MatrixXd>& Aeq,
                             const Eigen::Ref<const Eigen::VectorXd>& beq,
                             const Eigen::Ref<const Eigen::VectorXd>& lb,
                             const Eigen::Ref<const Eigen::VectorXd>& ub);

  const DenseQpResult& result() const { return result_; }
  const DenseQpSettings& settings() const { return settings_; }
  DenseQpSettings& mutable_settings() { return settings_; }

 private:
  static constexpr int kMaxKkt = kQpMaxVariables + kQpMaxEqualities;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                               kQpMaxVariables, kQpMaxVariables>;
  using EqMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                 kQpMaxEqualities, kQpMaxVariables>;
  using KktMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxKkt, kMaxKkt>;
  using KktVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxKkt, 1>;
  using Flags = Eigen::Array<bool, Eigen::Dynamic, 1, Eigen::ColMajor, kQpMaxVariables, 1>;

  void run_interior_point();
  void polish();
  /// Solves the KKT equations with the `pinned` variables at their bounds (upper where
  /// at_upper) and accepts the point when it passes the KKT check; true when accepted.
  bool solve_active_set(const Flags& pinned, const Flags& at_upper);
  // Assembles K = [H + diag(sigma) + delta I, A'; A, -delta I] with the pinned variables' rows
  // and columns replaced by identity, and factorises it. False on a non-finite matrix.
  bool factorize(const QpVector& sigma, const Flags& pinned, double delta);
  // Solves K [dz; v] = rhs (v = -dy) with iterative refinement against delta = 0.
  void solve_kkt(const KktVector& rhs, KktVector& sol);
  void compute_final_residuals();

  DenseQpSettings settings_;
  DenseQpResult result_;
  int n_ = 0, m_ = 0;
  // Problem copy.
  Matrix H_;
  QpVector f_, lb_, ub_;
  EqMatrix A_;
  QpEqualityVector b_;
  Flags has_lb_, has_ub_, fixed_;
  int num_bounds_ = 0;
  // Iterate and directions.
  QpVector z_, wl_, wu_, sl_, su_, sigma_, rd_, dz_, dwl_, dwu_, tmp_;
  QpEqualityVector y_, rp_, dy_;
  // KKT workspace.
  KktMatrix K_;
  double delta_ = 0.0;
  Flags pinned_;
  Eigen::PartialPivLU<KktMatrix> lu_;
  KktMatrix factored_;     ///< the matrix lu_ holds the factors of
  int factored_size_ = -1;  ///< its size (-1: nothing factored yet)
  KktVector rhs_, sol_, res_, corr_;
  // The last accepted active set (for warm_active_set); prev_n_ = -1: none yet.
  int prev_n_ = -1, prev_m_ = -1;
  Flags prev_lower_, prev_upper_;
};

}  // namespace quadmpc::target
