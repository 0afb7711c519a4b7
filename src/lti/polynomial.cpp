#include "ambra/lti/polynomial.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ambra::lti {

namespace {

std::vector<double> trim_leading_zeros(std::vector<double> c) {
  const auto first = std::find_if(c.begin(), c.end(), [](double v) { return v != 0.0; });
  c.erase(c.begin(), first);
  return c;
}

}  // namespace

Polynomial::Polynomial(std::vector<double> descending_coefficients)
    : coefficients_(trim_leading_zeros(std::move(descending_coefficients))) {
  for (double v : coefficients_) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("polynomial coefficient is not finite");
    }
  }
}

Polynomial Polynomial::Constant(double c) { return Polynomial({c}); }

Polynomial Polynomial::FromRoots(const std::vector<std::complex<double>>& roots, double gain) {
  // Multiply complex factors, then check that the imaginary parts cancelled: they do exactly
  // (up to rounding) only when the roots come in conjugate pairs.
  std::vector<std::complex<double>> c{gain};
  for (const auto& r : roots) {
    c.push_back(0.0);
    for (std::size_t k = c.size() - 1; k > 0; --k) c[k] -= r * c[k - 1];
  }
  double scale = 0.0;
  for (const auto& v : c) scale = std::max(scale, std::abs(v));
  std::vector<double> real(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (std::abs(c[k].imag()) > 1e-9 * std::max(scale, 1e-300)) {
      throw std::invalid_argument(
          "Polynomial::FromRoots: the roots are not closed under complex conjugation");
    }
    real[k] = c[k].real();
  }
  return Polynomial(std::move(real));
}

double Polynomial::coefficient_of_power(int k) const {
  if (k < 0 || k > degree()) return 0.0;
  return coefficients_[static_cast<std::size_t>(degree() - k)];
}

std::complex<double> Polynomial::evaluate(std::complex<double> s) const {
  std::complex<double> acc = 0.0;
  for (double c : coefficients_) acc = acc * s + c;
  return acc;
}

double Polynomial::evaluate(double s) const {
  double acc = 0.0;
  for (double c : coefficients_) acc = acc * s + c;
  return acc;
}

double Polynomial::evaluation_scale(std::complex<double> s) const {
  const double r = std::abs(s);
  double acc = 0.0;
  for (double c : coefficients_) acc = acc * r + std::abs(c);
  return acc;
}

std::vector<std::complex<double>> Polynomial::roots() const {
  const int n = degree();
  if (n <= 0) return {};
  // Exact zero roots are peeled off first: the companion matrix would give them only to within
  // sqrt(eps)-sized clusters for multiple roots at the origin.
  int zeros_at_origin = 0;
  while (zeros_at_origin < n &&
         coefficients_[static_cast<std::size_t>(n - zeros_at_origin)] == 0.0) {
    ++zeros_at_origin;
  }
  const int m = n - zeros_at_origin;
  std::vector<std::complex<double>> result(static_cast<std::size_t>(zeros_at_origin), 0.0);
  if (m == 0) return result;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(m, m);
  const double lead = coefficients_.front();
  for (int j = 0; j < m; ++j)
    companion(0, j) = -coefficients_[static_cast<std::size_t>(j + 1)] / lead;
  for (int i = 1; i < m; ++i) companion(i, i - 1) = 1.0;
  // Eigen's EigenSolver does not balance, so scale the companion matrix by a power-of-two
  // diagonal similarity (Parlett-Reinsch, as LAPACK dgebal) to keep root accuracy for
  // coefficients spanning many decades (AMB loop polynomials do: ω ~ 1e4 rad/s to high powers).
  for (int sweep = 0; sweep < 20; ++sweep) {
    bool changed = false;
    for (int i = 0; i < m; ++i) {
      double row = 0.0, col = 0.0;
      for (int j = 0; j < m; ++j) {
        if (j == i) continue;
        row += std::abs(companion(i, j));
        col += std::abs(companion(j, i));
      }
      if (row == 0.0 || col == 0.0) continue;
      double f = 1.0;
      const double s = row + col;
      while (col < row / 2.0) {
        col *= 2.0;
        row /= 2.0;
        f *= 2.0;
      }
      while (col >= row * 2.0) {
        col /= 2.0;
        row *= 2.0;
        f /= 2.0;
      }
      if ((row + col) < 0.95 * s) {
        changed = true;
        companion.row(i) /= f;
        companion.col(i) *= f;
      }
    }
    if (!changed) break;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
  const Eigen::VectorXcd ev = solver.eigenvalues();
  for (int i = 0; i < m; ++i) result.push_back(ev(i));
  return result;
}

Polynomial Polynomial::derivative() const {
  const int n = degree();
  if (n <= 0) return {};
  std::vector<double> c(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    c[static_cast<std::size_t>(k)] = coefficients_[static_cast<std::size_t>(k)] * (n - k);
  return Polynomial(std::move(c));
}

Polynomial operator+(const Polynomial& a, const Polynomial& b) {
  const int n = std::max(a.degree(), b.degree());
  if (n < 0) return {};
  std::vector<double> c(static_cast<std::size_t>(n + 1));
  for (int k = 0; k <= n; ++k) {
    c[static_cast<std::size_t>(n - k)] = a.coefficient_of_power(k) + b.coefficient_of_power(k);
  }
  return Polynomial(std::move(c));
}

Polynomial operator-(const Polynomial& a, const Polynomial& b) { return a + (-1.0) * b; }

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  if (a.is_zero() || b.is_zero()) return {};
  const auto& x = a.coefficients();
  const auto& y = b.coefficients();
  std::vector<double> c(x.size() + y.size() - 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < y.size(); ++j) c[i + j] += x[i] * y[j];
  }
  return Polynomial(std::move(c));
}

Polynomial operator*(double k, const Polynomial& a) {
  std::vector<double> c = a.coefficients();
  for (double& v : c) v *= k;
  return Polynomial(std::move(c));
}

}  // namespace ambra::lti
