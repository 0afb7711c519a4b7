#pragma once

#include <complex>
#include <vector>

namespace ambra::lti {

/// A real polynomial p(s) = c[0] s^n + c[1] s^(n-1) + ... + c[n], coefficients in descending
/// powers (the MATLAB convention, so that machine files read like textbook transfer functions).
/// Leading zeros are removed on construction; the zero polynomial has no coefficients and
/// degree -1.
class Polynomial {
 public:
  Polynomial() = default;
  /// Throws std::invalid_argument if a coefficient is not finite.
  explicit Polynomial(std::vector<double> descending_coefficients);
  /// The constant polynomial c.
  static Polynomial Constant(double c);
  /// k * prod_i (s - r_i). The roots must be closed under conjugation (within 1e-9 relative),
  /// otherwise the product is not real; throws std::invalid_argument then.
  static Polynomial FromRoots(const std::vector<std::complex<double>>& roots, double gain = 1.0);

  /// Degree; -1 for the zero polynomial.
  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  bool is_zero() const { return coefficients_.empty(); }
  const std::vector<double>& coefficients() const { return coefficients_; }
  /// Coefficient of s^k (0 when k exceeds the degree).
  double coefficient_of_power(int k) const;
  double leading_coefficient() const { return is_zero() ? 0.0 : coefficients_.front(); }

  /// Horner evaluation.
  std::complex<double> evaluate(std::complex<double> s) const;
  double evaluate(double s) const;
  /// Sum_k |c_k| |s|^k: scale of the rounding error of evaluate(s) (Higham, Accuracy and
  /// Stability of Numerical Algorithms, eq. 5.3), used to decide "numerically zero".
  double evaluation_scale(std::complex<double> s) const;

  /// Roots as eigenvalues of the companion matrix (balanced), degree() of them.
  std::vector<std::complex<double>> roots() const;
  Polynomial derivative() const;

  friend Polynomial operator+(const Polynomial& a, const Polynomial& b);
  friend Polynomial operator-(const Polynomial& a, const Polynomial& b);
  friend Polynomial operator*(const Polynomial& a, const Polynomial& b);
  friend Polynomial operator*(double k, const Polynomial& a);
  friend bool operator==(const Polynomial& a, const Polynomial& b) = default;

 private:
  std::vector<double> coefficients_;
};

}  // namespace ambra::lti
