#pragma once
// Eigenvalues and singular values of the design's small dense matrices, by LAPACK (DGEEV,
// DSYEV, DGESVD). One place for them: Eigen's eigen- and SVD solvers are templates that each
// translation unit would compile again for every matrix type it uses.
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace quadmpc::design {

/// The eigenvalues of the square matrix A (DGEEV), in LAPACK's order. Throws
/// std::runtime_error when the QR algorithm fails and std::invalid_argument when A is not square.
std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& A);

/// max |eigenvalue| of the square matrix A (0 for an empty one).
double spectral_radius(const Eigen::MatrixXd& A);

/// The symmetric eigen-decomposition S = V diag(w) V' of the symmetric matrix S (DSYEV, the
/// upper triangle is read): w ascending, the columns of V orthonormal.
struct SymmetricEigen {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
};
SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& S);
/// The eigenvalues of the symmetric matrix S, ascending (DSYEV without vectors).
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S);

/// The singular values of M, descending (DGESVD without vectors).
Eigen::VectorXd singular_values(const Eigen::MatrixXd& M);
/// The singular values of M (descending) and the whole left factor U (rows x rows) of M = U S V'.
Eigen::VectorXd singular_values(const Eigen::MatrixXd& M, Eigen::MatrixXd& U);

}  // namespace quadmpc::design
