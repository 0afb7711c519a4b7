#pragma once

#include <span>

#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// A continuous system discretized by the bilinear (Tustin) transform at sample period T [s]:
/// x_{k+1} = Φ x_k + Γ u_k, y_k = C_d x_k + D_d u_k with Φ = (I − aA)⁻¹(I + aA),
/// Γ = T (I − aA)⁻¹ B, C_d = C (I − aA)⁻¹, D_d = D + a C (I − aA)⁻¹ B, a = T/2 (trapezoidal
/// integration of the state equation; G. F. Franklin, J. D. Powell, M. Workman, "Digital Control
/// of Dynamic Systems", 3rd ed., 1998, Section 6.3). Its response at z = e^{jωT} is the
/// continuous one at s = (2/T) tan(ωT/2) j. The result's matrices are those of a discrete-time
/// system (lti::StateSpace does not record the sample time). Throws std::invalid_argument for a
/// sample period that is not finite and > 0, or when I − aA is singular (a pole at s = 2/T).
StateSpace discretize_bilinear(const StateSpace& continuous, double sample_period_s);

/// The exact discrete-time equivalent of a continuous system driven through a zero-order hold
/// at period T [s] and an input delay τ ≥ 0 [s] (computation and PWM delay, any value, not only
/// whole samples), sampled at the same instants t_k = kT: with τ = ℓT − mT, ℓ = ⌈τ/T⌉,
/// 0 ≤ m < 1 (the modified z-transform; Franklin, Powell, Workman, "Digital Control of Dynamic
/// Systems", 3rd ed., 1998, section 4.3.4),
///   x_{k+1} = Φ x_k + Γ₂ u_{k−ℓ} + Γ₁ u_{k−ℓ+1},   y_k = C x_k + D u_{k−ℓ},
///   Φ = e^{AT},  Γ₁ = ∫₀^{mT} e^{Aη} dη B,  Γ₂ = e^{AmT} ∫₀^{(1−m)T} e^{Aη} dη B,
/// the held inputs u_{k−ℓ} … u_{k−1} becoming ℓ·m extra states (a shift register; ℓ = 0 is the
/// plain ZOH equivalent, Γ = ∫₀^T e^{Aη} dη B, y_k = C x_k + D u_k). The integrals come from one
/// matrix exponential each of [A B; 0 0]·h (Van Loan, IEEE TAC 23(3), 1978), by Eigen's Padé
/// scaling and squaring. Dimensions: n + ℓm states, the inputs and outputs of `continuous`
/// (their names kept). Throws std::invalid_argument for a period that is not finite and > 0,
/// or a delay that is not finite, negative, or more than 1000 periods.
StateSpace discretize_zoh(const StateSpace& continuous, double sample_period_s,
                          double input_delay_s = 0.0);

/// G(e^{jωT}) of a discrete-time system at each ω [rad/s] (typically up to the Nyquist
/// frequency π/T), by the Hessenberg method of lti::HessenbergRealization evaluated on the unit
/// circle; a point on a pole (within rounding of |z − λ|) has status kAtPole.
FrequencyResponse discrete_frequency_response(const StateSpace& discrete, double sample_period_s,
                                              std::span<const double> omega_rad_s);

}  // namespace ambra::lti
