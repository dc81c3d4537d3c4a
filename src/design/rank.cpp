#include "quadmpc/design/rank.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "quadmpc/design/spectrum.hpp"

namespace quadmpc::design {

namespace {

int count_above(const Eigen::VectorXd& sv, double threshold) {
  int r = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv(i) > threshold) ++r;
  return r;
}

}  // namespace

int numerical_rank(const Eigen::MatrixXd& M, double rtol) {
  if (M.size() == 0) return 0;
  const Eigen::VectorXd sv = singular_values(M);
  if (!(sv(0) > 0.0)) return 0;
  return count_above(sv, rtol * sv(0));
}

int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rtol) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n)
    throw std::invalid_argument("controllability_rank: A must be n x n and B n x m (got A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) +
                                ", B " + std::to_string(B.rows()) + "x" +
                                std::to_string(B.cols()) + ")");
  if (n == 0 || B.cols() == 0) return 0;
  const double scale = std::max(A.norm(), B.norm());
  if (!(scale > 0.0)) return 0;
  const double tol = rtol * scale;

  // Staircase: with Aw the dynamics of the not-yet-reached part and Bw what drives it,
  // rotate Aw's coordinates by the left singular vectors of Bw; the first rk of them are
  // reached now, and the block of Aw coupling them into the rest drives the next step.
  Eigen::MatrixXd Aw = A, Bw = B;
  int reached = 0;
  while (Aw.rows() > 0) {
    Eigen::MatrixXd U;
    const int rk = count_above(singular_values(Bw, U), tol);
    if (rk == 0) break;
    reached += rk;
    const Eigen::Index rest = Aw.rows() - rk;
    if (rest == 0) break;
    const Eigen::MatrixXd At = U.transpose() * Aw * U;
    Bw = At.bottomLeftCorner(rest, rk);
    Aw = At.bottomRightCorner(rest, rest);
  }
  return reached;
}

int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double rtol) {
  if (C.cols() != A.rows())
    throw std::invalid_argument("observability_rank: C must have as many columns as A has rows");
  return controllability_rank(A.transpose(), C.transpose(), rtol);
}

int hautus_observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bd,
                              const Eigen::MatrixXd& C, const Eigen::MatrixXd& Cd,
                              double rtol) {
  const Eigen::Index n = A.rows(), nd = Bd.cols(), p = C.rows();
  if (A.cols() != n || Bd.rows() != n || C.cols() != n || Cd.rows() != p || Cd.cols() != nd)
    throw std::invalid_argument(
        "hautus_observability_rank: need A n x n, Bd n x nd, C p x n, Cd p x nd");
  Eigen::MatrixXd M(n + p, n + nd);
  M << Eigen::MatrixXd::Identity(n, n) - A, -Bd, C, Cd;
  return numerical_rank(M, rtol);
}

}  // namespace quadmpc::design
