#pragma once
// Numerical ranks for the structural checks of docs/model.md:
// (A, C) observable and rank [[I - A, -B_d], [C, C_d]] = n + n_d (Hautus).
#include <Eigen/Core>

namespace quadmpc::design {

/// Number of singular values above rtol * sigma_max (0 for an empty or zero matrix).
int numerical_rank(const Eigen::MatrixXd& M, double rtol = 1e-9);

/// Dimension of the controllable subspace of (A, B), by the orthogonal staircase
/// (controllability Hessenberg) reduction rather than the Krylov matrix [B AB ... A^{n-1}B],
/// whose columns scale like |A|^k and lose rank information for large n or |A| far from 1.
/// Each step takes an SVD of the current input block and counts singular values above
/// rtol * max(|A|_F, |B|_F). Equals n iff (A, B) is controllable.
int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rtol = 1e-9);

/// Dimension of the observable subspace: controllability_rank(A', C').
int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double rtol = 1e-9);

/// numerical_rank of [[I - A, -Bd], [C, Cd]]; equals n + n_d iff the disturbance-augmented
/// pair ([[A, Bd], [0, I]], [C, Cd]) is observable given (A, C) is (Hautus test at z = 1).
int hautus_observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bd,
                              const Eigen::MatrixXd& C, const Eigen::MatrixXd& Cd,
                              double rtol = 1e-9);

}  // namespace quadmpc::design
