#pragma once

#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/lti/state_space.hpp"

namespace ambra::analysis {

/// An integral relation evaluated two ways: by quadrature of the loop's frequency response, and
/// by the value the theory predicts from the loop's right-half-plane poles and zeros.
struct IntegralRelation {
  double numerical = 0.0;
  double predicted = 0.0;
};

/// Bode's sensitivity integral of a stable closed loop S = 1/(1 + L), L SISO and strictly proper
/// of relative degree ≥ 2 (Freudenberg–Looze 1985; paper 003 eq. 10):
///   ∫₀^∞ log|S(jω)| dω = π Σ Re p_i,   p_i the open-loop poles of L with Re p_i > 0.
/// Quadrature: adaptive Gauss–Kronrod between the points of a pole-aware grid, exp-sinh beyond;
/// L(jω) by Horner on its transfer-function polynomials, which keep full relative accuracy far
/// above the loop's dynamics where a state-space solve has a rounding floor.
/// Throws std::invalid_argument when L is not SISO or has relative degree < 2.
IntegralRelation bode_integral_of_loop(const lti::StateSpace& loop);

/// Poisson's integral of S = 1/(1 + L) at a real point z > 0 (Poisson–Jensen, with the RHP
/// zeros of S, i.e. the RHP poles p_i of L, factored out as a Blaschke product):
///   (1/π) ∫_{-∞}^{∞} log|S(jω)| z/(z² + ω²) dω = log|S(z)| + Σ log|(z + p_i)/(z - p_i)|.
/// At an RHP zero z0 of L, S(z0) = 1 and the right side is log B_CM for the self-sensing plant
/// (paper 003 eq. 13 and Theorem 5). Throws std::invalid_argument for z ≤ 0 or z a pole of L.
IntegralRelation poisson_integral_of_sensitivity(const lti::StateSpace& loop, double z_rad_s);

/// Poisson's integral of T = L/(1 + L) at a real point p > 0, the RHP zeros z_i of L (those of
/// T) factored out:
///   (1/π) ∫ log|T(jω)| p/(p² + ω²) dω = log|T(p)| + Σ log|(p + z_i)/(p - z_i)|.
/// At an RHP pole p0 of L, T(p0) = 1 (paper 003 eqs. 12, 14 and Theorems 4, 6). Throws
/// std::invalid_argument for p ≤ 0 or p a zero of L.
IntegralRelation poisson_integral_of_complementary(const lti::StateSpace& loop, double p_rad_s);

/// Constraint 1 as a given loop satisfies it: k is the relative degree of L, ω_c the smallest
/// frequency at or above the closed-loop bandwidth (last crossing of |T| = 1/√2) for which
/// ρ = sup_{ω ≥ ω_c} |T(jω)| (ω/ω_c)^k is at most 1, and ρ that supremum (on a dense pole-aware
/// grid refined at its maximum). Throws std::invalid_argument when L is not SISO.
HighFrequencyConstraint measure_constraint(const lti::StateSpace& loop);

}  // namespace ambra::analysis
