#pragma once

// Test-only: polynomials as coefficient vectors in descending powers (MATLAB's polyval, conv),
// for building reference loops by hand.

#include <complex>
#include <vector>

namespace ambra::testing {

using Coefficients = std::vector<double>;  // descending powers

inline std::complex<double> polyval(const Coefficients& p, std::complex<double> s) {
  std::complex<double> acc = 0.0;
  for (double c : p) acc = acc * s + c;
  return acc;
}

inline Coefficients conv(const Coefficients& a, const Coefficients& b) {
  Coefficients c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  }
  return c;
}

}  // namespace ambra::testing
