#pragma once
// Test systems for the design tests, built here by hand so these tests do not depend on the
// model component (docs/model.md Jacobians at hover, Luukkonen parameters).
#include <Eigen/Core>
#include <Eigen/LU>

#include "quadmpc/common/random.hpp"
#include "quadmpc/common/types.hpp"

namespace quadmpc::design::test {

inline constexpr double kMass = 0.468;     // [kg]
inline constexpr double kArm = 0.225;      // [m]
inline constexpr double kIxx = 4.856e-3;   // [kg m^2]
inline constexpr double kIyy = 4.856e-3;   // [kg m^2]
inline constexpr double kGravity = 9.81;   // [m/s^2]
inline constexpr double kDt = 0.1;         // [s]

/// Continuous hover Jacobians of the 10-state model.
inline void hover_continuous(StateMatrix& Ac, InputMatrix& Bc) {
  namespace si = state_index;
  Ac.setZero();
  Bc.setZero();
  Ac(si::kX, si::kVx) = Ac(si::kY, si::kVy) = Ac(si::kZ, si::kVz) = 1.0;
  Ac(si::kVx, si::kTheta) = kGravity;
  Ac(si::kVy, si::kPhi) = -kGravity;
  Ac(si::kPhi, si::kPhiDot) = 1.0;
  Ac(si::kTheta, si::kThetaDot) = 1.0;
  Bc.row(si::kVz).setConstant(1.0 / kMass);
  Bc(si::kPhiDot, 1) = kArm / kIxx;
  Bc(si::kPhiDot, 3) = -kArm / kIxx;
  Bc(si::kThetaDot, 2) = kArm / kIyy;
  Bc(si::kThetaDot, 0) = -kArm / kIyy;
}

/// Forward Euler: A = I + Ac dt, B = Bc dt (the paper's discretisation).
inline void hover_euler(StateMatrix& A, InputMatrix& B, double dt = kDt) {
  StateMatrix Ac;
  InputMatrix Bc;
  hover_continuous(Ac, Bc);
  A = StateMatrix::Identity() + Ac * dt;
  B = Bc * dt;
}

/// Exact zero-order hold by the exponential of [[Ac, Bc], [0, 0]] dt (design_test_systems.cpp:
/// the matrix exponential is compiled once for the design tests).
void hover_zoh(StateMatrix& A, InputMatrix& B, double dt = kDt);

/// B_d = dt [0; I3; 0]: wind acceleration [m/s^2] on the velocities (Euler).
inline DisturbanceMatrix wind_input(double dt = kDt) {
  DisturbanceMatrix Bd = DisturbanceMatrix::Zero();
  Bd.block<3, 3>(state_index::kVx, 0) = dt * Matrix3::Identity();
  return Bd;
}

/// Augmented observer model [[A, Bd], [0, I]], [C, Cd].
inline void augment(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& C,
                    const Eigen::MatrixXd& Cd, Eigen::MatrixXd& A_aug, Eigen::MatrixXd& C_aug) {
  const auto n = A.rows(), nd = Bd.cols(), p = C.rows();
  A_aug = Eigen::MatrixXd::Zero(n + nd, n + nd);
  A_aug.topLeftCorner(n, n) = A;
  A_aug.topRightCorner(n, nd) = Bd;
  A_aug.bottomRightCorner(nd, nd).setIdentity();
  C_aug.resize(p, n + nd);
  C_aug << C, Cd;
}

/// Matrix of independent standard normals from the project's own normal draw.
inline Eigen::MatrixXd normal_matrix(Random& rng, Eigen::Index rows, Eigen::Index cols) {
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = rng.normal();
  return M;
}

/// Random orthogonal matrix (QR of a normal matrix).
Eigen::MatrixXd random_orthogonal(Random& rng, Eigen::Index n);

/// Independent DARE oracle: the Riccati difference equation from P0 = Q, iterated until the
/// relative change is below rel_tol (converges to the stabilising solution for a
/// stabilisable, detectable pair). Returns the iteration count through iterations.
Eigen::MatrixXd riccati_fixed_point(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R, double rel_tol, int max_iterations, int* iterations);

}  // namespace quadmpc::design::test
