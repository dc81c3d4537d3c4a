#include "quadmpc/design/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstddef>
#include <stdexcept>
#include <string>

// LAPACK prototypes (gfortran ABI, as src/design/slicot.cpp): arguments by reference, INTEGER a
// 4-byte int, a hidden length (size_t) per CHARACTER argument at the end.
extern "C" {
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda, double* wr, double* wi,
            double* vl, const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork, int* info,
            std::size_t jobvl_len, std::size_t jobvr_len);
void dsyev_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w, double* work,
            const int* lwork, int* info, std::size_t jobz_len, std::size_t uplo_len);
void dgesvd_(const char* jobu, const char* jobvt, const int* m, const int* n, double* a, const int* lda, double* s,
             double* u, const int* ldu, double* vt, const int* ldvt, double* work, const int* lwork, int* info,
             std::size_t jobu_len, std::size_t jobvt_len);
}

namespace quadmpc::design {

namespace {

void require_square(const Eigen::MatrixXd& A, const char* what) {
  if (A.rows() != A.cols())
    throw std::invalid_argument(std::string(what) + ": a square matrix expected (got " + std::to_string(A.rows()) +
                                "x" + std::to_string(A.cols()) + ")");
}

void check(int info, const char* routine) {
  if (info != 0) throw std::runtime_error(std::string(routine) + " failed (INFO=" + std::to_string(info) + ")");
}

/// DSYEV with JOBZ = job on a copy of S.
SymmetricEigen dsyev(const Eigen::MatrixXd& S, char job) {
  require_square(S, "symmetric_eigen");
  SymmetricEigen e;
  const int n = static_cast<int>(S.rows());
  e.vectors = S;
  e.values.resize(n);
  if (n == 0) return e;
  const int lda = n, lwork = std::max(1, 3 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  int info = 0;
  dsyev_(&job, "U", &n, e.vectors.data(), &lda, e.values.data(), work.data(), &lwork, &info, 1, 1);
  check(info, "DSYEV");
  if (job == 'N') e.vectors.resize(0, 0);
  return e;
}

/// DGESVD with JOBU = jobu (no V) on a copy of M.
Eigen::VectorXd dgesvd(const Eigen::MatrixXd& M, char jobu, Eigen::MatrixXd* U) {
  const int m = static_cast<int>(M.rows()), n = static_cast<int>(M.cols());
  Eigen::VectorXd s(std::min(m, n));
  if (m == 0 || n == 0) {
    if (U) U->setIdentity(m, m);
    return s;
  }
  Eigen::MatrixXd a = M;
  Eigen::MatrixXd u(jobu == 'A' ? m : 1, jobu == 'A' ? m : 1);
  const int lda = m, ldu = static_cast<int>(u.rows()), ldvt = 1;
  const int lwork = std::max(1, std::max(3 * std::min(m, n) + std::max(m, n), 5 * std::min(m, n)));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  double vt = 0.0;
  int info = 0;
  dgesvd_(&jobu, "N", &m, &n, a.data(), &lda, s.data(), u.data(), &ldu, &vt, &ldvt, work.data(), &lwork, &info, 1,
          1);
  check(info, "DGESVD");
  if (U) *U = std::move(u);
  return s;
}

}  // namespace

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& A) {
  require_square(A, "eigenvalues");
  const int n = static_cast<int>(A.rows());
  if (n == 0) return {};
  Eigen::MatrixXd a = A;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  const int lda = n, ldv = 1, lwork = std::max(1, 4 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  double v = 0.0;
  int info = 0;
  dgeev_("N", "N", &n, a.data(), &lda, wr.data(), wi.data(), &v, &ldv, &v, &ldv, work.data(), &lwork, &info, 1, 1);
  check(info, "DGEEV");
  std::vector<std::complex<double>> out(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {wr[i], wi[i]};
  return out;
}

double spectral_radius(const Eigen::MatrixXd& A) {
  double r = 0.0;
  for (const auto& z : eigenvalues(A)) r = std::max(r, std::abs(z));
  return r;
}

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& S) { return dsyev(S, 'V'); }

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S) { return dsyev(S, 'N').values; }

Eigen::VectorXd singular_values(const Eigen::MatrixXd& M) { return dgesvd(M, 'N', nullptr); }

Eigen::VectorXd singular_values(const Eigen::MatrixXd& M, Eigen::MatrixXd& U) { return dgesvd(M, 'A', &U); }

}  // namespace quadmpc::design
