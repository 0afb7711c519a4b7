#pragma once

// Coordinates of a point of the complex plane relative to a direction e^{iθ}, and angles reduced
// to [0, 2π): the arithmetic of support functions shared by the convex sets and the numerical
// range (private to the geometry layer).

#include <cmath>
#include <complex>

#include "ambra/numerics/constants.hpp"

namespace ambra::geometry::internal {

/// Re(e^{-iθ} z) for (c, s) = (cos θ, sin θ): the coordinate along the normal direction e^{iθ}.
inline double along(std::complex<double> z, double c, double s) {
  return z.real() * c + z.imag() * s;
}

/// Im(e^{-iθ} z): the coordinate along the tangent direction i·e^{iθ}.
inline double tangential(std::complex<double> z, double c, double s) {
  return z.imag() * c - z.real() * s;
}

/// θ reduced to [0, 2π).
inline double reduce_angle(double theta) {
  double t = std::fmod(theta, numerics::kTwoPi);
  if (t < 0.0) t += numerics::kTwoPi;
  if (t >= numerics::kTwoPi) t = 0.0;
  return t;
}

}  // namespace ambra::geometry::internal
