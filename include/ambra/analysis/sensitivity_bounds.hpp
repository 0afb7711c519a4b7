#pragma once

namespace ambra::analysis {

/// Constraint 1 of paper 003 (after Looze and Freudenberg 1991): beyond the bandwidth ω_c the
/// loop has rolled off as
///   |S(jω) - 1| = |T(jω)| ≤ ρ (ω_c/ω)^k   for all ω ≥ ω_c,
/// with ρ ∈ (0, 1] and k ≥ 0 the relative degree of L.
struct HighFrequencyConstraint {
  double bandwidth_rad_s = 0.0;  ///< ω_c [rad/s], > 0
  double level = 1.0;            ///< ρ [-], in (0, 1]
  int relative_degree = 2;       ///< k [-], ≥ 0

  /// Throws std::invalid_argument naming the field (wc, rho, k) and its allowed range.
  void validate() const;
};

/// B_CM = |(p0 + z0)/(p0 - z0)| (eqs. 13, 14, 16): the controller-independent lower bound on
/// both ‖S‖∞ and ‖T‖∞ of the self-sensing loop. +∞ when p0 = z0. Both arguments in rad/s, > 0.
double self_sensing_bound(double p0_rad_s, double z0_rad_s);

/// Bode's sensitivity integral for an open-loop unstable L of relative degree ≥ 2 (eq. 10,
/// Freudenberg–Looze 1985): ∫₀^∞ log|S(jω)| dω = π Σ Re p_i over the RHP poles. Here π·p0.
double bode_sensitivity_integral(double p0_rad_s);

/// Theorem 3 (PM sensitivity under Constraint 1). From eq. 10, bounding log|S| by log‖S‖∞ on
/// [0, ω_c] and by log(1 + ρ(ω_c/ω)^k) beyond:
///   ‖S_PM‖∞ ≥ exp[π p0/ω_c - ∫₁^∞ log(1 + ρ u^{-k}) du].
/// (The paper prints (ω/ω_c)^k, an OCR slip: that integral diverges.) The integral is evaluated
/// as ∫₀¹ log(1 + ρvᵏ)/v² dv (v = 1/u, a smooth integrand for k ≥ 2) by adaptive Gauss–Kronrod
/// quadrature; for k = 2 it is -log(1 + ρ) + 2√ρ·atan(√ρ). Requires k ≥ 2 (for k ≤ 1 the
/// integral diverges): throws std::invalid_argument otherwise.
double theorem3_sensitivity_pm(double p0_rad_s, const HighFrequencyConstraint& c);

/// Theorem 4 (PM complementary sensitivity). From the Poisson integral of T at p0, T(p0) = 1:
///   ‖T_PM‖∞ ≥ (1/ρ)^{α-1} [ (p0/ω_c)^{α-1} e^{I(φ_c)/(2φ_c)} ]^k,
/// φ_c = atan(ω_c/p0), α = (π/2)/φ_c, I(φ) = Cl₂(2φ) + Cl₂(π - 2φ).
double theorem4_complementary_pm(double p0_rad_s, const HighFrequencyConstraint& c);

/// Theorem 5 (CM sensitivity). From the Poisson integral of S at z0, S(z0) = 1, S(p0) = 0:
///   ‖S_CM‖∞ ≥ B_CM^β exp[-(1/ψ_c) ∫_{ω_c}^∞ log(1 + ρ(ω_c/ω)^k) z0/(z0² + ω²) dω],
/// ψ_c = atan(ω_c/z0), β = (π/2)/ψ_c. (The paper prints the integral over (-∞, ∞) and
/// (ω/z0)^k, OCR slips: the relation holds over |ω| > ω_c only, counted once with weight 2/π.)
/// The integral is evaluated by adaptive Gauss–Kronrod quadrature in θ = atan(ω/z0) ∈ [ψ_c, π/2].
double theorem5_sensitivity_cm(double p0_rad_s, double z0_rad_s, const HighFrequencyConstraint& c);

/// Theorem 6 (CM complementary sensitivity), the Poisson integral of T at p0 with the RHP zero
/// z0 of T factored out as a Blaschke product:
///   ‖T_CM‖∞ ≥ B_CM^α (1/ρ)^{α-1} [ (p0/ω_c)^{α-1} e^{I(φ_c)/(2φ_c)} ]^k.
double theorem6_complementary_cm(double p0_rad_s, double z0_rad_s,
                                 const HighFrequencyConstraint& c);

/// The integral relations themselves, by direct quadrature over ω (not θ), without the
/// closed forms: used to cross-check Theorems 3–6. Each returns the same bound as its theorem.
double theorem3_by_quadrature(double p0_rad_s, const HighFrequencyConstraint& c);
double theorem4_by_quadrature(double p0_rad_s, const HighFrequencyConstraint& c);
double theorem5_by_quadrature(double p0_rad_s, double z0_rad_s, const HighFrequencyConstraint& c);
double theorem6_by_quadrature(double p0_rad_s, double z0_rad_s, const HighFrequencyConstraint& c);

/// ISO 14839-3 zone forced by a peak sensitivity (zone limits A/B 3, B/C 4, C/D 5 on ‖S‖∞):
/// 'A' below 3, 'B' in [3, 4), 'C' in [4, 5), 'D' from 5 on.
char iso14839_zone(double peak_sensitivity);

}  // namespace ambra::analysis
