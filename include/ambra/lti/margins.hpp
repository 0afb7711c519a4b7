#pragma once

#include <vector>

#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"

namespace ambra::lti {

/// A gain margin at a phase crossover ω_pc where L(jω_pc) is real and negative: the loop stays
/// on the critical point's boundary when L is multiplied by `gain` = -1/L(jω_pc). gain > 1 is an
/// upper (increase) margin, gain < 1 a lower (decrease) margin, as for open-loop unstable
/// plants such as magnetic bearings.
struct GainMargin {
  double gain = 0.0;           ///< multiplicative factor [-]
  double gain_db = 0.0;        ///< 20·log10(gain) [dB]
  double frequency_rad_s = 0;  ///< ω_pc (0 for the DC crossing)
};

/// A phase margin at a gain crossover ω_gc where |L(jω_gc)| = 1.
struct PhaseMargin {
  double phase_deg = 0.0;        ///< 180° + ∠L(jω_gc), wrapped to (-180°, 180°] [deg]
  double frequency_rad_s = 0.0;  ///< ω_gc
  double delay_margin_s = 0.0;   ///< phase (rad) / ω_gc: the pure delay that closes the margin;
                                 ///< +∞ is never produced, negative phase gives 0
};

/// SISO stability margins of a loop transfer function L, under negative feedback 1/(1 + L).
struct StabilityMargins {
  /// All roots of d + n (L = n/d) in the open left half plane: the closed-loop poles including
  /// any factor that n and d share, so a cancelled unstable pole counts as unstable.
  bool closed_loop_stable = false;
  std::vector<GainMargin> gain_margins;    ///< every phase crossover, ascending in frequency
  std::vector<PhaseMargin> phase_margins;  ///< every gain crossover, ascending in frequency
  double delay_margin_s = 0.0;  ///< smallest delay margin over the gain crossovers; +∞ if none
  double modulus_margin = 0.0;  ///< 1/‖S‖∞, S = 1/(1+L): least distance from L(jω) to -1
  double sensitivity_peak_frequency_rad_s = 0.0;
  /// Balanced (σ = 0) disk margin α = 1/‖S - 1/2‖∞ (Seiler, Packard, Gahinet, IEEE CSM 2020):
  /// the loop tolerates simultaneous gain in [(2-α)/(2+α), (2+α)/(2-α)] and phase ±2·atan(α/2).
  double disk_margin = 0.0;
  double disk_gain_lower = 0.0;  ///< max(0, (2-α)/(2+α)) [-]
  double disk_gain_upper = 0.0;  ///< (2+α)/(2-α) [-], +∞ when α ≥ 2
  double disk_phase_deg = 0.0;   ///< 2·atan(α/2) [deg]
};

/// Margins of a SISO loop L given as a transfer function. Crossovers are exact: the gain
/// crossovers are the positive real roots of |n(jω)|² - |d(jω)|² (a polynomial in ω), the phase
/// crossovers those of Im[n(jω)·conj d(jω)] with Re L(jω) < 0 (and ω = 0 when L(0) is finite
/// and negative), each polished by Newton steps on log|L(jω)| or ∠L(jω) (the same roots, better
/// scaled than the polynomial). Modulus and disk margins come from hinf_norm() of the closed
/// loop; they are 0 when the closed loop is unstable (the disk fields then follow from α = 0:
/// gains 1, phase 0). Crossovers at ω = ∞ are not reported, nor the continua of a loop with
/// |L| ≡ 1 or L real on the whole axis (their polynomial vanishes identically). Throws
/// std::invalid_argument when L is not SISO or not proper.
StabilityMargins stability_margins(const TransferFunction& loop);
/// Margins of a SISO loop given in state space, without polynomials (whose coefficients
/// overflow for a few hundred states): after balancing, the gain crossovers are the zeros on the
/// imaginary axis of Φ(s) = L(s)·L(-s) - 1 and the phase crossovers those of Ψ(s) = L(s) - L(-s)
/// with Re L < 0, both 2n-state systems whose zeros transmission_zeros() gives in O(n³); each is
/// polished by Newton steps on log|L(jω)| or ∠L(jω), evaluated with dL/ds = -C(sI - A)⁻²B in
/// O(n²) by one Hessenberg realization. closed_loop_stable: every eigenvalue of
/// A - B(1 + D)⁻¹C (all modes of the realization, hidden ones included) lies left of the band
/// of imaginary_axis_band(); modulus and disk margins as for the transfer function. The same
/// crossovers as the transfer-function route to rounding (tested on every loop of its tests).
/// Throws std::invalid_argument when the loop is not SISO.
StabilityMargins stability_margins(const StateSpace& loop);

}  // namespace ambra::lti
