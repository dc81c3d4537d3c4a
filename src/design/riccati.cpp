#include "quadmpc/design/riccati.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "design/slicot.hpp"
#include "quadmpc/design/spectrum.hpp"

namespace quadmpc::design {

namespace {

std::string shape(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void check_inputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R) {
  const auto n = A.rows();
  const auto m = B.cols();
  std::ostringstream why;
  if (n < 1 || A.cols() != n) why << "A must be square and non-empty (got " << shape(A) << ")";
  else if (m < 1 || B.rows() != n) why << "B must be " << n << "xm, m >= 1 (got " << shape(B) << ")";
  else if (Q.rows() != n || Q.cols() != n) why << "Q must be " << n << "x" << n << " (got " << shape(Q) << ")";
  else if (R.rows() != m || R.cols() != m) why << "R must be " << m << "x" << m << " (got " << shape(R) << ")";
  else if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite())
    why << "A, B, Q and R must be finite";
  const std::string msg = why.str();
  if (!msg.empty()) throw std::invalid_argument("solve_dare: " + msg);
}

}  // namespace

double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd S = R + B.transpose() * P * B;
  const Eigen::MatrixXd BtPA = B.transpose() * P * A;
  const Eigen::MatrixXd res =
      A.transpose() * P * A - P - BtPA.transpose() * S.ldlt().solve(BtPA) + Q;
  double scale = std::max(P.cwiseAbs().maxCoeff(), Q.cwiseAbs().maxCoeff());
  if (!(scale > 0.0)) scale = 1.0;
  return res.cwiseAbs().maxCoeff() / scale;
}

DareResultXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  check_inputs(A, B, Q, R);
  const auto n = A.rows();
  const auto m = B.cols();
  DareResultXd out;
  out.P = Eigen::MatrixXd::Zero(n, n);
  out.K = Eigen::MatrixXd::Zero(m, n);

  // SB02OD reads only the upper triangles of Q and R (UPLO='U'); a non-symmetric weight
  // would be silently replaced by its upper part, so it is rejected as bad input.
  const double qs = std::max(1.0, Q.cwiseAbs().maxCoeff());
  const double rs = std::max(1.0, R.cwiseAbs().maxCoeff());
  if ((Q - Q.transpose()).cwiseAbs().maxCoeff() > 1e-12 * qs ||
      (R - R.transpose()).cwiseAbs().maxCoeff() > 1e-12 * rs) {
    throw std::invalid_argument("solve_dare: Q and R must be symmetric");
  }
  if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success) {
    throw std::invalid_argument("solve_dare: R must be positive definite");
  }

  const internal::Sb02odOutput sol = internal::sb02od_discrete(A, B, Q, R);
  if (sol.info != 0) {
    out.error = sol.message;
    return out;
  }
  if (!sol.X.allFinite()) {
    out.error = "SB02OD returned a non-finite solution";
    return out;
  }
  out.P = 0.5 * (sol.X + sol.X.transpose());
  const Eigen::MatrixXd S = R + B.transpose() * out.P * B;
  out.K = S.ldlt().solve(B.transpose() * out.P * A);
  out.residual = dare_residual(A, B, Q, R, out.P);
  const Eigen::MatrixXd Acl = A - B * out.K;
  out.closed_loop_spectral_radius = spectral_radius(Acl);

  const double p_scale = std::max(out.P.cwiseAbs().maxCoeff(), 1e-300);
  const double p_min = symmetric_eigenvalues(out.P).minCoeff();
  std::ostringstream why;
  if (!(out.closed_loop_spectral_radius < 1.0)) {
    why << "solution is not stabilising: rho(A - BK) = " << out.closed_loop_spectral_radius
        << " (is (A, B) stabilisable and (Q, A) free of unobservable modes on the unit circle?)";
  } else if (!(out.residual <= kDareResidualTolerance)) {
    why << "DARE residual " << out.residual << " above " << kDareResidualTolerance
        << " (ill-conditioned problem; SB02OD rcond = " << sol.rcond << ")";
  } else if (p_min < -1e-10 * p_scale) {
    why << "P is not positive semidefinite (min eigenvalue " << p_min << ")";
  }
  out.error = why.str();
  out.ok = out.error.empty();
  return out;
}

template <int NX>
BasicDareResult<NX> solve_dare(const StateMatrixN<NX>& A, const std::type_identity_t<InputMatrixN<NX>>& B,
                               const std::type_identity_t<StateMatrixN<NX>>& Q, const InputWeightMatrix& R) {
  const DareResultXd dyn = solve_dare(Eigen::MatrixXd(A), Eigen::MatrixXd(B),
                                      Eigen::MatrixXd(Q), Eigen::MatrixXd(R));
  BasicDareResult<NX> out;
  out.P = dyn.P;
  out.K = dyn.K;
  out.residual = dyn.residual;
  out.closed_loop_spectral_radius = dyn.closed_loop_spectral_radius;
  out.ok = dyn.ok;
  out.error = dyn.error;
  return out;
}

template BasicDareResult<kPaperStates> solve_dare(const StateMatrixN<kPaperStates>&,
                                                  const InputMatrixN<kPaperStates>&,
                                                  const StateMatrixN<kPaperStates>&, const InputWeightMatrix&);
template BasicDareResult<kFullStates> solve_dare(const StateMatrixN<kFullStates>&,
                                                 const InputMatrixN<kFullStates>&,
                                                 const StateMatrixN<kFullStates>&, const InputWeightMatrix&);

}  // namespace quadmpc::design
