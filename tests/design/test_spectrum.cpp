// The LAPACK spectra against matrices built with known ones: Q D Q' with Q random orthogonal
// (eigenvalues, the symmetric decomposition), rotation blocks (complex pairs), U S V' (singular
// values and the left factor), and the errors for a non-square matrix.
#include <gtest/gtest.h>

#include <algorithm>
#include <Eigen/LU>
#include <complex>
#include <stdexcept>
#include <vector>

#include "design_test_systems.hpp"
#include "quadmpc/design/spectrum.hpp"

using namespace quadmpc;
using namespace quadmpc::design;

namespace {

bool by_real_then_imag(const std::complex<double>& a, const std::complex<double>& b) {
  return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
}

}  // namespace

TEST(Spectrum, EigenvaluesOfASimilarityTransformWithComplexPairs) {
  Random rng(21);
  // Block diagonal: 0.9, -0.4, 0.0 and the pairs 0.5 +- 0.3i, -0.2 +- 1.1i.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(7, 7);
  D(0, 0) = 0.9;
  D(1, 1) = -0.4;
  D(2, 2) = 0.0;
  D.block<2, 2>(3, 3) << 0.5, -0.3, 0.3, 0.5;
  D.block<2, 2>(5, 5) << -0.2, -1.1, 1.1, -0.2;
  const Eigen::MatrixXd T = test::normal_matrix(rng, 7, 7) + 3.0 * Eigen::MatrixXd::Identity(7, 7);
  const Eigen::MatrixXd A = T * D * T.inverse();
  std::vector<std::complex<double>> got = eigenvalues(A);
  std::vector<std::complex<double>> want = {{0.9, 0}, {-0.4, 0}, {0, 0}, {0.5, 0.3}, {0.5, -0.3}, {-0.2, 1.1}, {-0.2, -1.1}};
  ASSERT_EQ(got.size(), want.size());
  std::sort(got.begin(), got.end(), by_real_then_imag);
  std::sort(want.begin(), want.end(), by_real_then_imag);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_LT(std::abs(got[i] - want[i]), 1e-10) << i;
  EXPECT_NEAR(spectral_radius(A), std::abs(std::complex<double>(-0.2, 1.1)), 1e-10);
  EXPECT_TRUE(eigenvalues(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_EQ(spectral_radius(Eigen::MatrixXd(0, 0)), 0.0);
}

TEST(Spectrum, SymmetricDecompositionIsAscendingAndOrthonormal) {
  Random rng(22);
  const Eigen::MatrixXd Q = test::random_orthogonal(rng, 6);
  Eigen::VectorXd w(6);
  w << 3.0, -1.0, 0.25, 7.5, 0.0, -2.0;
  const Eigen::MatrixXd S = Q * w.asDiagonal() * Q.transpose();
  const SymmetricEigen e = symmetric_eigen(S);
  Eigen::VectorXd sorted = w;
  std::sort(sorted.data(), sorted.data() + sorted.size());
  EXPECT_LT((e.values - sorted).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((symmetric_eigenvalues(S) - sorted).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((e.vectors.transpose() * e.vectors - Eigen::MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((S * e.vectors - e.vectors * e.values.asDiagonal()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Spectrum, SingularValuesAndTheLeftFactor) {
  Random rng(23);
  const Eigen::MatrixXd U0 = test::random_orthogonal(rng, 5), V0 = test::random_orthogonal(rng, 3);
  Eigen::MatrixXd S0 = Eigen::MatrixXd::Zero(5, 3);
  S0.diagonal() << 4.0, 1.5, 0.0;  // rank 2
  const Eigen::MatrixXd M = U0 * S0 * V0.transpose();
  const Eigen::VectorXd s = singular_values(M);
  ASSERT_EQ(s.size(), 3);
  EXPECT_NEAR(s(0), 4.0, 1e-12);
  EXPECT_NEAR(s(1), 1.5, 1e-12);
  EXPECT_NEAR(s(2), 0.0, 1e-12);
  Eigen::MatrixXd U;
  EXPECT_LT((singular_values(M, U) - s).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(U.rows(), 5);
  ASSERT_EQ(U.cols(), 5);
  EXPECT_LT((U.transpose() * U - Eigen::MatrixXd::Identity(5, 5)).cwiseAbs().maxCoeff(), 1e-12);
  // U' M has the singular values' rows first and nothing below the rank.
  const Eigen::MatrixXd R = U.transpose() * M;
  EXPECT_NEAR(R.row(0).norm(), 4.0, 1e-12);
  EXPECT_NEAR(R.row(1).norm(), 1.5, 1e-12);
  EXPECT_LT(R.bottomRows(3).norm(), 1e-12);
}

TEST(Spectrum, ANonSquareMatrixIsAnError) {
  EXPECT_THROW(eigenvalues(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(symmetric_eigen(Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
}
