#pragma once

#include <complex>
#include <vector>

namespace ambra::lti {

/// n points log-spaced from omega_min to omega_max inclusive (both > 0, omega_min < omega_max,
/// n ≥ 2). Units are whatever the caller uses (rad/s inside ambra). Throws std::invalid_argument.
std::vector<double> log_grid(double omega_min, double omega_max, int n);
/// n points linearly spaced from omega_min to omega_max inclusive (n ≥ 2).
std::vector<double> linear_grid(double omega_min, double omega_max, int n);

/// Options of pole_aware_grid().
struct PoleAwareGridOptions {
  int base_points = 400;           ///< log-spaced background points over [omega_min, omega_max]
  int points_per_resonance = 41;   ///< extra points clustered around each lightly damped pole
  double damping_threshold = 0.3;  ///< poles with |ζ| below this get a cluster

  /// Throws std::invalid_argument naming the field: base_points in [2, 10⁷], points_per_resonance
  /// in [0, 10⁵], damping_threshold finite and ≥ 0.
  void validate() const;
};

/// A log grid over [omega_min, omega_max] [rad/s] refined around every pole λ = -ζω_n ± jω_d with
/// |ζ| < damping_threshold (lightly damped unstable poles too) and ω_d inside the range: points
/// ω = ω_d + |ζ|ω_n·tan(θ_k) for θ_k evenly spaced in (-π/2, π/2), i.e. evenly spaced in the
/// phase of the resonance, so the half-power band of width 2|ζ|ω_n gets about half the cluster
/// however small ζ is (tested down to ζ = 1e-4), and ω_d itself is a grid point. Cluster points
/// outside [omega_min, omega_max] are dropped. Sorted and strictly increasing: points within
/// 1e-12 relative of the previous one (repeated poles give clusters equal to rounding) are dropped.
/// Throws std::invalid_argument for a bad range, base_points < 2, points_per_resonance < 0, a
/// negative damping_threshold or a pole that is not finite.
std::vector<double> pole_aware_grid(const std::vector<std::complex<double>>& poles,
                                    double omega_min, double omega_max,
                                    const PoleAwareGridOptions& options = {});

/// A range [omega_min, omega_max] that covers the dynamics of the given poles and zeros: two
/// decades below the smallest and above the largest nonzero magnitude (1e-2..1e2 rad/s if none).
/// Magnitudes up to 1e3·ε times the largest are rounding residue of roots at the origin and count
/// as zero. Throws std::invalid_argument for a value that is not finite.
std::pair<double, double> default_frequency_range(const std::vector<std::complex<double>>& poles,
                                                  const std::vector<std::complex<double>>& zeros);

}  // namespace ambra::lti
