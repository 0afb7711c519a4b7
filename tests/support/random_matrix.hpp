#pragma once

// Test-only: reproducible matrices of independent standard normal entries.

#include <Eigen/Dense>
#include <random>

namespace ambra::testing {

inline Eigen::MatrixXd random_gaussian_matrix(std::mt19937& gen, int rows, int cols) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) x(i, j) = normal(gen);
  return x;
}

}  // namespace ambra::testing
