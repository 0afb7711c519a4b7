#pragma once

// Test-only: reproducible matrices of independent standard normal entries.

#include <Eigen/Dense>
#include <complex>
#include <random>

namespace ambra::testing {

inline Eigen::MatrixXd random_gaussian_matrix(std::mt19937& gen, int rows, int cols) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) x(i, j) = normal(gen);
  return x;
}

/// A complex matrix with independent standard normal real and imaginary parts.
inline Eigen::MatrixXcd random_complex_matrix(std::mt19937& gen, int n) {
  return random_gaussian_matrix(gen, n, n).cast<std::complex<double>>() +
         std::complex<double>(0.0, 1.0) *
             random_gaussian_matrix(gen, n, n).cast<std::complex<double>>();
}

/// A random unitary matrix: the Q factor of a random complex matrix.
inline Eigen::MatrixXcd random_unitary_matrix(std::mt19937& gen, int n) {
  const Eigen::HouseholderQR<Eigen::MatrixXcd> qr(random_complex_matrix(gen, n));
  return qr.householderQ() * Eigen::MatrixXcd::Identity(n, n);
}

}  // namespace ambra::testing
