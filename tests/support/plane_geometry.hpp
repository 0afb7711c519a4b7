#pragma once

// Test-only plane geometry, written independently of the library's geometry layer so that tests
// can check polygons and support functions against it.

#include <algorithm>
#include <complex>
#include <vector>

namespace ambra::testing {

inline constexpr std::complex<double> kI(0.0, 1.0);

/// Re(e^{-iθ} z): the coordinate of z along the direction e^{iθ}.
inline double along(std::complex<double> z, double theta) {
  return std::real(std::polar(1.0, -theta) * z);
}

/// Im(conj(a)·b), the z-component of a × b: > 0 when b is counter-clockwise from a.
inline double cross(std::complex<double> a, std::complex<double> b) {
  return a.real() * b.imag() - a.imag() * b.real();
}

/// Whether some vertex of `poly` lies within `tol` of z.
inline bool has_vertex_near(const std::vector<std::complex<double>>& poly, std::complex<double> z,
                            double tol) {
  return std::any_of(poly.begin(), poly.end(),
                     [&](std::complex<double> v) { return std::abs(v - z) <= tol; });
}

}  // namespace ambra::testing
