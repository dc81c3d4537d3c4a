#pragma once
// Small dense kernels of the riccati IPM on fixed-size blocks: the PSD Cholesky factorisations,
// products with upper triangular factors unrolled over the column index, the step to the
// boundary and the infinity norm.
#include <algorithm>
#include <cmath>
#include <utility>

#include "solvers/riccati/settings.hpp"

namespace quadmpc::solvers::QUADMPC_RICCATI_NS {

/// Largest |entry| of v, 0 for an empty v.
double inf_norm(const auto& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

/// Largest alpha in (0, cap] with v + alpha dv >= 0.
template <typename V>
double step_to_boundary(const V& v, const V& dv, double cap) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv(i) < 0.0) cap = std::min(cap, -v(i) / dv(i));
  }
  return cap;
}

/// In-place Cholesky factor (lower triangle of A; the strict upper part is left as it was) of a
/// symmetric PSD matrix. The first `strict` pivots must be positive (the inputs: R~ + B'PB is
/// positive definite); a later pivot at or below 1e-14 times its diagonal entry is a direction
/// of zero curvature (a cost-to-go that is flat there) and gets a zero column. False on a
/// non-positive strict pivot or a NaN. Only the leading m x m block is factorised: the rest must
/// already be its own factor (the fixed inputs' unit pivots without coupling).
template <int n>
bool psd_cholesky(Eigen::Matrix<double, n, n>& A, int strict, int m = n) {
  for (int j = 0; j < m; ++j) {
    const double a_jj = A(j, j);
    double d = a_jj;
    for (int l = 0; l < j; ++l) d -= A(j, l) * A(j, l);
    if (!(d > 1e-14 * std::abs(a_jj))) {
      if (j < strict || std::isnan(d)) return false;
      for (int i = j; i < m; ++i) A(i, j) = 0.0;
      continue;
    }
    // 1 / sqrt(d) = sqrt(d) / d: the square root and the division run side by side.
    const double ljj = std::sqrt(d);
    const double inv = ljj * (1.0 / d);
    A(j, j) = ljj;
    for (int i = j + 1; i < m; ++i) {
      double v = A(i, j);
      for (int l = 0; l < j; ++l) v -= A(i, l) * A(j, l);
      A(i, j) = v * inv;
    }
  }
  return true;
}

/// Column J of psd_cholesky<kStates>(A, 0) (the same operations in the same order), with
/// fixed-length column segments: L(J.., J) = A(J.., J) - sum_l L(J.., l) L(J, l),
/// then the pivot test and the scaling.
template <int J>
bool psd_cholesky_column(StateMatrix& A) {
  constexpr int m = kStates - J;
  const double a_jj = A(J, J);
  auto c = A.col(J).template tail<m>();
  for (int l = 0; l < J; ++l) c -= A(J, l) * A.col(l).template tail<m>();
  const double d = c(0);
  if (!(d > 1e-14 * std::abs(a_jj))) {
    if (std::isnan(d)) return false;
    c.setZero();
    return true;
  }
  const double ljj = std::sqrt(d);  // 1 / ljj = ljj / d: square root and division side by side
  c(0) = ljj;
  c.template tail<m - 1>() *= ljj * (1.0 / d);
  return true;
}
template <int... J>
bool psd_cholesky_states(StateMatrix& A, std::integer_sequence<int, J...>) {
  return (psd_cholesky_column<J>(A) && ...);
}

/// U with U'U = M for a symmetric PSD M given by its lower triangle (overwritten): psd_cholesky
/// (no strict pivots; a flat direction gets a zero row of U), then U = L'.
inline bool psd_cholesky_upper(StateMatrix& M, StateMatrix& U) {
  if (!psd_cholesky_states(M, std::make_integer_sequence<int, kStates>{})) return false;
  U = M.transpose().triangularView<Eigen::Upper>();
  return true;
}

/// y += P x with P = U'U.
inline void gram_mul_add(const StateMatrix& U, const StateVector& x, StateVector& y) {
  StateVector ux;
  ux.noalias() = U.lazyProduct(x);
  y.noalias() += U.transpose().lazyProduct(ux);
}

// Products with upper triangular factors, unrolled at compile time over the column index so
// that every column segment has a fixed length (column l of an upper triangular matrix has
// l + 1 entries): Y' Z and the lower triangle of Y'Y for an upper triangular Y.

/// M(i, j) = Y(:, i)' Z(:, j), j < nz, for an upper triangular Y (Z dense).
template <int... I>
void upper_t_times(const StateMatrix& Y, const InputMatrix& Z, int nz,
                   Eigen::Matrix<double, kStates, kInputs>& M, std::integer_sequence<int, I...>) {
  for (int j = 0; j < nz; ++j) {
    ((M(I, j) = Y.col(I).template head<I + 1>().dot(Z.col(j).template head<I + 1>())), ...);
  }
}

/// M(i, j) += Y(:, i)' Y(:, j) for i >= j, Y upper triangular: the overlap is rows 0..j.
template <int J>
void upper_gram_column(const StateMatrix& Y, StateMatrix& M) {
  const auto yj = Y.col(J).template head<J + 1>();
  for (int i = J; i < kStates; ++i) M(i, J) += Y.col(i).template head<J + 1>().dot(yj);
}
template <int... J>
void upper_gram(const StateMatrix& Y, StateMatrix& M, std::integer_sequence<int, J...>) {
  (upper_gram_column<J>(Y, M), ...);
}

/// Lower triangle of M -= X(:, 0..nz) X(:, 0..nz)' (column J from row J down: fixed lengths).
template <int J>
void lower_rank_update_column(const Eigen::Matrix<double, kStates, kInputs>& X, int nz,
                              StateMatrix& M) {
  auto m = M.col(J).template tail<kStates - J>();
  for (int l = 0; l < nz; ++l) m -= X(J, l) * X.col(l).template tail<kStates - J>();
}
template <int... J>
void lower_rank_update(const Eigen::Matrix<double, kStates, kInputs>& X, int nz, StateMatrix& M,
                       std::integer_sequence<int, J...>) {
  (lower_rank_update_column<J>(X, nz, M), ...);
}

using StateIndices = std::make_integer_sequence<int, kStates>;

}  // namespace quadmpc::solvers::QUADMPC_RICCATI_NS
