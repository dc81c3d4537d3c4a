#pragma once
// Pole placement for the disturbance observer on the augmented model [s; d]
// (docs/model.md: eig(A_aug - L C_aug) at the paper's 13 values,
// multi-output, computed on the dual system).
#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace quadmpc::design {

/// Default admissible |achieved - desired|. A value of multiplicity k in a defective closed
/// loop (one Jordan block) is computed only to ~(eps |A_cl|)^(1/k) (about 1e-5 for k = 3),
/// while the mean of its k computed copies is accurate to ~eps. The acceptance test is
/// therefore: every cluster mean within tolerance, and every single eigenvalue within
/// max(tolerance, 100 (eps |A_cl|_F)^(1/k)).
inline constexpr double kPlacementTolerance = 1e-5;

/// Observer gain L with eig(A - L C) = desired.
struct PlacementResult {
  Eigen::MatrixXd L;  ///< n x p observer gain: xhat+ = A xhat + ... + L (y - C xhat)
  /// eig(A - L C) as computed, achieved[i] matched to desired[i].
  std::vector<std::complex<double>> achieved;
  double max_eigenvalue_error = 0.0;  ///< max_i |achieved[i] - desired[i]| (absolute)
  /// max over groups of equal desired values of |mean(achieved in group) - desired value|
  double max_cluster_mean_error = 0.0;
  bool ok = false;     ///< all n placed and the errors within tolerance (see above)
  std::string error;   ///< empty when ok
  std::string warning; ///< SB01BD's numerical-stability warning (large gain steps), if any
};

/// State-feedback gain F with eig(A - B F) = desired, for u = -F x.
struct StateFeedbackResult {
  Eigen::MatrixXd F;  ///< m x n
  std::vector<std::complex<double>> achieved;  ///< eig(A - B F), matched to desired
  double max_eigenvalue_error = 0.0;
  double max_cluster_mean_error = 0.0;
  bool ok = false;
  std::string error;
  std::string warning;
};

/// Observer gain by SLICOT SB01BD (Varga's Schur method) on the dual pair (A', C').
/// desired: exactly n values, real or in complex-conjugate pairs (any order), repeated
/// values allowed. Placement failures (unobservable modes, too few placed, achieved
/// spectrum off by more than tolerance) are a status, not an exception.
/// Throws std::invalid_argument on inconsistent sizes, non-finite values, or a complex
/// value without its conjugate.
PlacementResult place_observer(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                               const std::vector<std::complex<double>>& desired,
                               double tolerance = kPlacementTolerance);

/// State-feedback counterpart (SB01BD on (A, B) directly; u = -F x).
StateFeedbackResult place_state_feedback(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const std::vector<std::complex<double>>& desired,
                                         double tolerance = kPlacementTolerance);

/// Pairs computed eigenvalues with desired ones (same count) by repeatedly taking the
/// globally closest unpaired (desired, computed) pair. Writes the computed value paired
/// with desired[i] to matched[i] (if non-null) and returns the largest paired distance.
double match_eigenvalues(const std::vector<std::complex<double>>& desired,
                         const std::vector<std::complex<double>>& computed,
                         std::vector<std::complex<double>>* matched);

}  // namespace quadmpc::design
