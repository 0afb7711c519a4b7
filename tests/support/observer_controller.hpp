#pragma once

// Test-only: an observer-based stabilizing controller for a SISO plant, by Ackermann's formula
// (exact pole placement for the small plants of the tests). Controller synthesis proper is the
// library's job (issue 8); the tests need independent, known-stabilizing controllers.

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "ambra/lti/polynomial.hpp"
#include "ambra/lti/state_space.hpp"

namespace ambra::testing {

/// K with eig(A - b·K) = poles: K = e_nᵀ W⁻¹ Δ(A), W = [b, Ab, ..., A^{n-1}b].
inline Eigen::RowVectorXd ackermann(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                    const std::vector<std::complex<double>>& poles) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd w(n, n);
  Eigen::VectorXd v = b;
  for (Eigen::Index i = 0; i < n; ++i) {
    w.col(i) = v;
    v = a * v;
  }
  const std::vector<double> c = lti::Polynomial::FromRoots(poles).coefficients();
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(n, n);
  for (double ci : c) delta = delta * a + ci * Eigen::MatrixXd::Identity(n, n);
  Eigen::RowVectorXd en = Eigen::RowVectorXd::Zero(n);
  en(n - 1) = 1.0;
  return en * w.fullPivLu().inverse() * delta;
}

/// Controller C(s) = K (sI - A + bK + lC)^{-1} l from the plant output y to -u, so that the loop
/// L = P·C closes as 1/(1 + L) (negative feedback, the papers' convention). The closed-loop
/// poles are `regulator_poles` ∪ `observer_poles` (separation principle).
inline lti::StateSpace observer_controller(
    const lti::StateSpace& plant, const std::vector<std::complex<double>>& regulator_poles,
    const std::vector<std::complex<double>>& observer_poles) {
  const Eigen::MatrixXd& a = plant.a();
  const Eigen::RowVectorXd k = ackermann(a, plant.b().col(0), regulator_poles);
  const Eigen::VectorXd l =
      ackermann(a.transpose(), plant.c().row(0).transpose(), observer_poles).transpose();
  const Eigen::MatrixXd ac = a - plant.b() * k - l * plant.c();
  return lti::StateSpace(ac, l, k, Eigen::MatrixXd::Zero(1, 1), {"y"}, {"minus_u"});
}

}  // namespace ambra::testing
