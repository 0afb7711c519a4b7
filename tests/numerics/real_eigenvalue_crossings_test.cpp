#include "ambra/numerics/real_eigenvalue_crossings.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace ambra::numerics {
namespace {

// A(s) = diag(1 + j(s − 1), 3 + j(0.5 − s)): one eigenvalue crosses the real axis at s = 1 with
// λ = 1, the other at s = 0.5 with λ = 3, both transversally (as in the mixed-μ sweeps). The
// bisection halves the grid interval to 1e-15 and the eigenvalues of a diagonal matrix are
// exact, so s and λ come out to 1e-14.
Eigen::VectorXcd spectrum(double s) {
  Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(2, 2);
  a(0, 0) = std::complex<double>(1.0, s - 1.0);
  a(1, 1) = std::complex<double>(3.0, 0.5 - s);
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(a, false).eigenvalues();
}

TEST(RealEigenvalueCrossings, FindsWhereEigenvaluesCrossTheRealAxis) {
  std::vector<std::pair<double, double>> found;
  find_real_eigenvalue_crossings(
      spectrum, [](int k) { return 0.05 + 0.2 * k; }, 9,
      [](std::complex<double>, std::complex<double>) { return false; },
      [&](double s, double lambda) { found.emplace_back(s, lambda); });
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0].first, 0.5, 1e-14);
  EXPECT_NEAR(found[0].second, 3.0, 1e-14);
  EXPECT_NEAR(found[1].first, 1.0, 1e-14);
  EXPECT_NEAR(found[1].second, 1.0, 1e-14);
}

// skip() passes over every sign change; a range without crossings reports none.
TEST(RealEigenvalueCrossings, SkipAndNoCrossing) {
  int calls = 0;
  find_real_eigenvalue_crossings(
      spectrum, [](int k) { return 0.05 + 0.2 * k; }, 9,
      [](std::complex<double>, std::complex<double>) { return true; },
      [&](double, double) { ++calls; });
  EXPECT_EQ(calls, 0);
  find_real_eigenvalue_crossings(
      spectrum, [](int k) { return -3.0 + 0.2 * k; }, 10,
      [](std::complex<double>, std::complex<double>) { return false; },
      [&](double, double) { ++calls; });
  EXPECT_EQ(calls, 0);  // s ≤ −1: Im of the first stays < 0, of the second > 0
}

// follow_eigenvalues pairs each previous eigenvalue with its nearest unused current one.
TEST(RealEigenvalueCrossings, FollowPairsNearestNeighbours) {
  Eigen::VectorXcd previous(3), current(3);
  previous << 1.0, 2.0, 3.0;
  current << 3.1, 0.9, 2.2;
  const Eigen::VectorXcd followed = follow_eigenvalues(previous, current);
  EXPECT_EQ(followed(0), std::complex<double>(0.9));
  EXPECT_EQ(followed(1), std::complex<double>(2.2));
  EXPECT_EQ(followed(2), std::complex<double>(3.1));
}

}  // namespace
}  // namespace ambra::numerics
