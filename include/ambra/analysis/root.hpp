#pragma once

#include <complex>
#include <optional>
#include <vector>

namespace ambra::analysis {

/// A pole or zero λ [rad/s] with its natural frequency and damping (as MATLAB's damp()).
struct Root {
  std::complex<double> value_rad_s;
  double natural_frequency_rad_s = 0.0;  ///< ω_n = |λ|
  double natural_frequency_hz = 0.0;     ///< ω_n / 2π
  /// ζ = -Re λ / |λ|, in [-1, 1] (negative: unstable); absent for λ = 0, where it is undefined.
  std::optional<double> damping;
};

/// The root of λ: ω_n = |λ|, f_n = ω_n/2π, ζ = −Re λ/|λ| (absent for λ = 0).
Root make_root(std::complex<double> lambda);
std::vector<Root> make_roots(const std::vector<std::complex<double>>& values);

}  // namespace ambra::analysis
