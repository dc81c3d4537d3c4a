#include "design_test_systems.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <unsupported/Eigen/MatrixFunctions>

namespace quadmpc::design::test {

void hover_zoh(StateMatrix& A, InputMatrix& B, double dt) {
  StateMatrix Ac;
  InputMatrix Bc;
  hover_continuous(Ac, Bc);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(kStates + kInputs, kStates + kInputs);
  M.topLeftCorner(kStates, kStates) = Ac * dt;
  M.topRightCorner(kStates, kInputs) = Bc * dt;
  const Eigen::MatrixXd E = M.exp();
  A = E.topLeftCorner(kStates, kStates);
  B = E.topRightCorner(kStates, kInputs);
}

Eigen::MatrixXd random_orthogonal(Random& rng, Eigen::Index n) {
  return Eigen::HouseholderQR<Eigen::MatrixXd>(normal_matrix(rng, n, n)).householderQ();
}

Eigen::MatrixXd riccati_fixed_point(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R, double rel_tol, int max_iterations, int* iterations) {
  Eigen::MatrixXd P = Q;
  int k = 0;
  for (; k < max_iterations; ++k) {
    const Eigen::MatrixXd BtPA = B.transpose() * P * A;
    const Eigen::MatrixXd S = R + B.transpose() * P * B;
    Eigen::MatrixXd next = A.transpose() * P * A - BtPA.transpose() * S.llt().solve(BtPA) + Q;
    next = 0.5 * (next + next.transpose());
    const double change = (next - P).cwiseAbs().maxCoeff() / next.cwiseAbs().maxCoeff();
    P = next;
    if (change < rel_tol) break;
  }
  if (iterations) *iterations = k;
  return P;
}

}  // namespace quadmpc::design::test
