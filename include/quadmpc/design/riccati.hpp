#pragma once
// Discrete algebraic Riccati equation for the terminal cost V_f = e'Pe and the LQR gain
// (docs/model.md: P from the DARE of (A, B, Q, R)).
#include <Eigen/Core>
#include <string>
#include <type_traits>

#include "quadmpc/common/types.hpp"

namespace quadmpc::design {

/// Stabilising DARE solution for the 10-state controller model.
///   P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q,   K = (R + B'PB)^-1 B'PA,   u = -K e.
/// Solver failures (not stabilisable, ill-posed) are reported by ok = false and error,
/// never thrown.
template <int NX>
struct BasicDareResult {
  StateMatrixN<NX> P = StateMatrixN<NX>::Zero();  ///< symmetric, PSD (PD when Q is PD)
  GainMatrixN<NX> K = GainMatrixN<NX>::Zero();    ///< LQR gain, u = -K e
  double residual = 0.0;  ///< max|A'PA - P - A'PB(R+B'PB)^-1 B'PA + Q| / max(max|P|, max|Q|)
  double closed_loop_spectral_radius = 0.0;  ///< rho(A - B K), < 1 when ok
  bool ok = false;
  std::string error;  ///< empty when ok
};
using DareResult = BasicDareResult<kStates>;

/// Same result with dynamic sizes, for any (n, m).
struct DareResultXd {
  Eigen::MatrixXd P;  ///< n x n
  Eigen::MatrixXd K;  ///< m x n
  double residual = 0.0;
  double closed_loop_spectral_radius = 0.0;
  bool ok = false;
  std::string error;
};

/// Relative residual above which a returned solution is not trusted (ok = false).
inline constexpr double kDareResidualTolerance = 1e-8;

/// Solves the DARE with SLICOT SB02OD (generalized Schur method, stable deflating
/// subspace), then symmetrises P, forms K, and checks the residual, P >= 0 and
/// rho(A - BK) < 1. Q must be symmetric PSD (its PSD-ness is not checked).
/// Throws std::invalid_argument on inconsistent dimensions, non-finite entries, a
/// non-symmetric Q or R, or an R that is not positive definite.
template <int NX>
BasicDareResult<NX> solve_dare(const StateMatrixN<NX>& A, const std::type_identity_t<InputMatrixN<NX>>& B,
                               const std::type_identity_t<StateMatrixN<NX>>& Q, const InputWeightMatrix& R);

/// Dynamic-size overload: A n x n, B n x m, Q n x n, R m x m.
DareResultXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// The DARE residual A'PA - P - A'PB(R+B'PB)^-1 B'PA + Q in max-abs norm, relative to
/// max(max|P|, max|Q|) (1 if both are zero). Independent of the solver.
double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const Eigen::MatrixXd& P);

}  // namespace quadmpc::design
