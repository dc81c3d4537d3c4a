#pragma once
// Internal wrapper around the two SLICOT routines the design component needs.
// Not a public header: SLICOT (Fortran 77) stays out of include/quadmpc.
//
// Both wrappers take Eigen matrices (column-major, as Fortran wants), copy them into
// scratch storage, check the dimensions before the call (a negative INFO would reach
// LAPACK's XERBLA, which in the reference implementation prints and STOPs the process),
// and translate INFO into a status plus a one-line message.
#include <Eigen/Core>
#include <string>

namespace quadmpc::design::internal {

/// Outcome of SB02OD on the discrete-time algebraic Riccati equation.
struct Sb02odOutput {
  Eigen::MatrixXd X;      ///< n x n solution (as returned, not symmetrised)
  double rcond = 0.0;     ///< SLICOT's reciprocal condition estimate of the final solve
  int info = 0;           ///< SLICOT INFO (0 = success)
  std::string message;    ///< empty on success, else what INFO means
};

/// X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q, stabilising solution.
/// SB02OD with DICO='D', JOBB='B', FACT='N', UPLO='U', JOBL='Z', SORT='S'.
/// Preconditions (asserted, they are bugs if violated): A n x n, B n x m, Q n x n, R m x m.
Sb02odOutput sb02od_discrete(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Outcome of SB01BD (Varga's Schur method for pole assignment).
struct Sb01bdOutput {
  Eigen::MatrixXd F;  ///< m x n, SLICOT's sign: eig(A + B F) = assigned eigenvalues
  int nfp = 0;        ///< eigenvalues left fixed because |lambda| < alpha
  int nap = 0;        ///< eigenvalues actually assigned
  int nup = 0;        ///< uncontrollable eigenvalues detected
  int iwarn = 0;      ///< number of steps violating |F_i| <= 100 |A| / |B|
  int info = 0;       ///< SLICOT INFO (0 = success)
  std::string message;
};

/// Discrete-time pole assignment (DICO='D'). wr/wi: the n desired eigenvalues, complex
/// pairs consecutive. alpha: eigenvalues of A with modulus < alpha are left untouched
/// (pass 0 to move all of them). tol <= 0 selects SLICOT's default n eps max(|A|_1, |B|_1).
Sb01bdOutput sb01bd_discrete(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::VectorXd& wr, const Eigen::VectorXd& wi,
                             double alpha, double tol);

}  // namespace quadmpc::design::internal
