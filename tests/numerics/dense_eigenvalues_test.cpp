#include "ambra/numerics/dense_eigenvalues.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>
#include <optional>
#include <vector>

namespace ambra::numerics {
namespace {

using Complex = std::complex<double>;

std::vector<Complex> sorted(const Eigen::VectorXcd& v) {
  std::vector<Complex> out(v.begin(), v.end());
  std::sort(out.begin(), out.end(), [](Complex x, Complex y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return out;
}

TEST(DenseEigenvalues, BlockDiagonalMatrixHasItsClosedFormEigenvalues) {
  // diag(-2, [[-1, 3], [-3, -1]], 5) rotated by an orthogonal Q: eigenvalues -2, -1 ± 3i, 5.
  // Backward stable QR: |Δλ| ≲ n·ε·‖A‖ ≈ 4·2.2e-16·6, so 1e-13 holds with margin.
  Eigen::Matrix4d d = Eigen::Matrix4d::Zero();
  d(0, 0) = -2.0;
  d(1, 1) = d(2, 2) = -1.0;
  d(1, 2) = 3.0;
  d(2, 1) = -3.0;
  d(3, 3) = 5.0;
  const Eigen::Matrix4d q =
      Eigen::HouseholderQR<Eigen::Matrix4d>(Eigen::Matrix4d::Random()).householderQ();
  const std::optional<Eigen::VectorXcd> lambda = dense_eigenvalues(q * d * q.transpose());
  ASSERT_TRUE(lambda.has_value());
  const std::vector<Complex> got = sorted(*lambda);
  const std::vector<Complex> want{{-2.0, 0.0}, {-1.0, -3.0}, {-1.0, 3.0}, {5.0, 0.0}};
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(std::abs(got[k] - want[k]), 0.0, 1e-13) << k;
  }
  // A real matrix's complex eigenvalues come in exact conjugate pairs.
  EXPECT_EQ(got[1], std::conj(got[2]));
}

TEST(DenseEigenvalues, BalancingKeepsBadlyScaledEigenvaluesAccurate) {
  // D⁻¹ A D with D = diag(1, 1e8, 1e-8), entries 1e16 apart: similar to A = [[1, 1, 0],
  // [0, 2, 1], [0, 0, 3]] (eigenvalues 1, 2, 3, well separated). Each scaled entry carries an
  // ε-relative rounding, which balancing keeps ε-relative in A's own scale: 1e-12 absolute.
  Eigen::Matrix3d a;
  a << 1.0, 1.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 3.0;
  const Eigen::Vector3d scale(1.0, 1e8, 1e-8);
  const Eigen::Matrix3d scaled = scale.cwiseInverse().asDiagonal() * a * scale.asDiagonal();
  const std::vector<Complex> got = sorted(*dense_eigenvalues(scaled));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(got[k] - double(k + 1)), 0.0, 1e-12) << k;
}

TEST(DenseEigenvalues, NonFiniteAndEmptyMatrices) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  a(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(dense_eigenvalues(a).has_value());
  EXPECT_EQ(dense_eigenvalues(Eigen::MatrixXd(0, 0))->size(), 0);
}

TEST(DenseEigenDecomposition, VectorsSatisfyTheEigenEquation) {
  // ‖A V − V Λ‖ ≤ n·ε·‖A‖ for dgeev's backward-stable vectors (unit columns): 1e-12·‖A‖ at
  // n = 40 leaves a factor ~100 over 40·2.2e-16. Complex pairs come as exact conjugate columns.
  std::srand(7);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(40, 40);
  const std::optional<EigenDecomposition> e = dense_eigen_decomposition(a);
  ASSERT_TRUE(e.has_value());
  const Eigen::MatrixXcd residual =
      a.cast<Complex>() * e->vectors - e->vectors * e->values.asDiagonal();
  EXPECT_LT(residual.norm(), 1e-12 * a.norm());
  for (Eigen::Index j = 0; j < 40; ++j) {
    EXPECT_NEAR(e->vectors.col(j).norm(), 1.0, 1e-12);
    if (e->values(j).imag() > 0.0) {
      EXPECT_EQ(e->values(j + 1), std::conj(e->values(j)));
      EXPECT_EQ(e->vectors.col(j + 1), e->vectors.col(j).conjugate());
    }
  }
}

TEST(DenseGeneralizedEigenvalues, PencilWithAnInfiniteEigenvalue) {
  // A − λB with A = diag(2, 3, 1), B = diag(1, 0, 4) rotated on both sides: λ = 2, 1/4 and ∞
  // (β = 0 to rounding of ‖B‖).
  const Eigen::Matrix3d a = Eigen::Vector3d(2.0, 3.0, 1.0).asDiagonal();
  const Eigen::Matrix3d b = Eigen::Vector3d(1.0, 0.0, 4.0).asDiagonal();
  const Eigen::Matrix3d q =
      Eigen::HouseholderQR<Eigen::Matrix3d>(Eigen::Matrix3d::Random()).householderQ();
  const Eigen::Matrix3d z =
      Eigen::HouseholderQR<Eigen::Matrix3d>(Eigen::Matrix3d::Random()).householderQ();
  const auto pencil = dense_generalized_eigenvalues(q * a * z, q * b * z);
  ASSERT_TRUE(pencil.has_value());
  std::vector<double> finite;
  int infinite = 0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(pencil->beta(k), 0.0);
    if (pencil->beta(k) <= 1e-14 * std::abs(pencil->alpha(k))) {
      ++infinite;
    } else {
      const Complex lambda = pencil->alpha(k) / pencil->beta(k);
      EXPECT_NEAR(lambda.imag(), 0.0, 1e-13);
      finite.push_back(lambda.real());
    }
  }
  EXPECT_EQ(infinite, 1);
  std::sort(finite.begin(), finite.end());
  ASSERT_EQ(finite.size(), 2u);
  EXPECT_NEAR(finite[0], 0.25, 1e-13);
  EXPECT_NEAR(finite[1], 2.0, 1e-13);
}

TEST(HessenbergForm, IsAnOrthogonalSimilarityToUpperHessenberg) {
  // QᵀAQ = H, QᵀQ = I and H zero below the subdiagonal, to the backward error of Householder
  // reduction (≈ n·ε·‖A‖ = 30·2.2e-16·‖A‖; 1e-12 relative leaves a factor ~100).
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(30, 30);
  const HessenbergForm f = hessenberg_form(a);
  const double scale = a.norm();
  EXPECT_LT((f.q.transpose() * f.q - Eigen::MatrixXd::Identity(30, 30)).norm(), 1e-12);
  EXPECT_LT((f.q.transpose() * a * f.q - f.h).norm(), 1e-12 * scale);
  for (int j = 0; j < 30; ++j) {
    for (int i = j + 2; i < 30; ++i) EXPECT_EQ(f.h(i, j), 0.0);
  }
}

}  // namespace
}  // namespace ambra::numerics
