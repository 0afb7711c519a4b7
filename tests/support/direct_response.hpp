#pragma once

// Test-only reference: G(s) = C (sI - A)^-1 B + D by a full-pivoting dense solve, written
// independently of the library's frequency-response code so that tests can compare against it.

#include <Eigen/Dense>
#include <complex>

#include "ambra/lti/state_space.hpp"

namespace ambra::testing {

inline Eigen::MatrixXcd direct_response(const lti::StateSpace& sys, std::complex<double> s) {
  const Eigen::Index n = sys.num_states();
  if (n == 0) return sys.d().cast<std::complex<double>>();
  const Eigen::MatrixXcd m =
      s * Eigen::MatrixXcd::Identity(n, n) - sys.a().cast<std::complex<double>>();
  const Eigen::MatrixXcd x = m.fullPivLu().solve(sys.b().cast<std::complex<double>>());
  return sys.c().cast<std::complex<double>>() * x + sys.d().cast<std::complex<double>>();
}

/// Largest entrywise |x - y| relative to the largest |y|: the agreement measure of the tests.
inline double relative_difference(const Eigen::MatrixXcd& x, const Eigen::MatrixXcd& y) {
  return (x - y).cwiseAbs().maxCoeff() / y.cwiseAbs().maxCoeff();
}

}  // namespace ambra::testing
