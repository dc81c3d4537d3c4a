#include "design/slicot.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <vector>

// Fortran prototypes (gfortran ABI): every argument by reference, INTEGER and LOGICAL are
// 4-byte int, and each CHARACTER argument adds a hidden length (size_t) at the end.
extern "C" {
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             double* a, const int* lda, double* b, const int* ldb, double* q, const int* ldq,
             double* r, const int* ldr, double* l, const int* ldl, double* rcond, double* x,
             const int* ldx, double* alfar, double* alfai, double* beta, double* s,
             const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork,
             int* info, std::size_t dico_len, std::size_t jobb_len, std::size_t fact_len,
             std::size_t uplo_len, std::size_t jobl_len, std::size_t sort_len);

void sb01bd_(const char* dico, const int* n, const int* m, const int* np, const double* alpha,
             double* a, const int* lda, double* b, const int* ldb, double* wr, double* wi,
             int* nfp, int* nap, int* nup, double* f, const int* ldf, double* z,
             const int* ldz, const double* tol, double* dwork, const int* ldwork, int* iwarn,
             int* info, std::size_t dico_len);
}

namespace quadmpc::design::internal {

namespace {

std::string sb02od_message(int info) {
  switch (info) {
    case 0: return "";
    case 1: return "SB02OD: the extended matrix pencil is singular (INFO=1)";
    case 2: return "SB02OD: the QZ algorithm failed (INFO=2)";
    case 3: return "SB02OD: reordering of the generalized eigenvalues failed (INFO=3)";
    case 4: return "SB02OD: after reordering, roundoff moved eigenvalues across the unit circle "
                   "(INFO=4)";
    case 5: return "SB02OD: the stable deflating subspace does not have dimension n; (A, B) is "
                   "not stabilisable or (Q, A) has modes on the unit circle (INFO=5)";
    case 6: return "SB02OD: singular matrix when forming X = Y2 Y1^-1; (A, B) is probably not "
                   "stabilisable (INFO=6)";
    default: return "SB02OD: INFO=" + std::to_string(info);
  }
}

std::string sb01bd_message(int info) {
  switch (info) {
    case 0: return "";
    case 1: return "SB01BD: reduction of A to real Schur form failed (INFO=1)";
    case 2: return "SB01BD: reordering of the real Schur form failed (INFO=2)";
    case 3: return "SB01BD: fewer eigenvalues given than assignable; some assignable eigenvalues "
                   "were left unmodified (INFO=3)";
    case 4: return "SB01BD: attempt to place a complex pair on a real eigenvalue (INFO=4)";
    default: return "SB01BD: INFO=" + std::to_string(info);
  }
}

}  // namespace

Sb02odOutput sb02od_discrete(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  assert(A.cols() == n && B.rows() == n && Q.rows() == n && Q.cols() == n);
  assert(R.rows() == m && R.cols() == m);
  assert(n >= 1 && m >= 1);

  // Scratch copies: SLICOT documents A, B, Q, R as input only, but the Fortran interface
  // is not const, so never hand it the caller's storage.
  Eigen::MatrixXd a = A, b = B, q = Q, r = R;
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(1, 1);  // JOBL='Z': not referenced, LDL >= 1
  Sb02odOutput out;
  out.X = Eigen::MatrixXd::Zero(n, n);

  const int p = 0;  // FACT='N': P unused
  const int lda = n, ldb = n, ldq = n, ldr = m, ldl = 1, ldx = n;
  const int lds = 2 * n + m, ldt = 2 * n + m, ldu = 2 * n;
  std::vector<double> alfar(2 * n), alfai(2 * n), beta(2 * n);
  std::vector<double> s(static_cast<std::size_t>(lds) * (2 * n + m));
  std::vector<double> t(static_cast<std::size_t>(ldt) * (2 * n));
  std::vector<double> u(static_cast<std::size_t>(ldu) * (2 * n));
  std::vector<int> iwork(std::max({1, m, 2 * n}));
  std::vector<int> bwork(2 * n);
  // Documented minimum MAX(7(2N+1)+16, 16N, 2N+M, 3M); the routine's own comments warn
  // it can be too small for DGGES, and release 5.0 has no workspace query, so be generous.
  const int ldwork_min = std::max({7 * (2 * n + 1) + 16, 16 * n, 2 * n + m, 3 * m});
  const int ldwork = std::max(ldwork_min, 64 * (2 * n + m) + (2 * n + m) * (2 * n + m));
  std::vector<double> dwork(ldwork);
  const double tol = 0.0;  // <= 0: SLICOT's default (machine epsilon)
  int info = 0;

  sb02od_("D", "B", "N", "U", "Z", "S", &n, &m, &p, a.data(), &lda, b.data(), &ldb, q.data(),
          &ldq, r.data(), &ldr, l.data(), &ldl, &out.rcond, out.X.data(), &ldx, alfar.data(),
          alfai.data(), beta.data(), s.data(), &lds, t.data(), &ldt, u.data(), &ldu, &tol,
          iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  assert(info >= 0 && "SB02OD rejected an argument: a bug in this wrapper");
  out.info = info;
  out.message = sb02od_message(info);
  return out;
}

Sb01bdOutput sb01bd_discrete(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::VectorXd& wr, const Eigen::VectorXd& wi,
                             double alpha, double tol) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int np = static_cast<int>(wr.size());
  assert(A.cols() == n && B.rows() == n && wi.size() == np);
  assert(n >= 1 && m >= 1 && np <= n && alpha >= 0.0);

  Eigen::MatrixXd a = A, b = B;  // A is overwritten with the closed-loop Schur form
  Eigen::VectorXd wr_io = wr, wi_io = wi;  // reordered on exit: assigned ones first
  Sb01bdOutput out;
  out.F = Eigen::MatrixXd::Zero(m, n);
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(n, n);
  const int lda = n, ldb = n, ldf = m, ldz = n;
  const int ldwork_min = std::max({1, 5 * m, 5 * n, 2 * n + 4 * m});
  const int ldwork = std::max(ldwork_min, 64 * n);  // DGEES prefers more than 5N
  std::vector<double> dwork(ldwork);
  int info = 0;

  sb01bd_("D", &n, &m, &np, &alpha, a.data(), &lda, b.data(), &ldb, wr_io.data(), wi_io.data(),
          &out.nfp, &out.nap, &out.nup, out.F.data(), &ldf, z.data(), &ldz, &tol, dwork.data(),
          &ldwork, &out.iwarn, &info, 1);
  assert(info >= 0 && "SB01BD rejected an argument: a bug in this wrapper");
  out.info = info;
  out.message = sb01bd_message(info);
  return out;
}

}  // namespace quadmpc::design::internal
