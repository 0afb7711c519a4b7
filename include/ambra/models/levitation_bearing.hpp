#pragma once

#include "ambra/lti/state_space.hpp"

namespace ambra::models {

/// Physical parameters of the two-electromagnet, single-degree-of-freedom bearing of
/// Thibeault, Smith, Paden and Antaki (paper 003, Figure 1 and Table 1). SI units throughout.
/// Each electromagnet is a C-core with two poles of area A_g; the bar sits between two opposed
/// magnets with nominal gaps G0.
struct LevitationBearingParameters {
  double mu0 = 4e-7 * 3.14159265358979323846;  ///< permeability of air μ0 [H/m]
  double turns = 0.0;                          ///< N, turns per coil [-]
  double gap_area_m2 = 0.0;                    ///< A_g, pole face area [m²]
  double mass_kg = 0.0;                        ///< m, mass of the bar [kg]
  double nominal_gap_m = 0.0;                  ///< G0 [m]
  double resistance_ohm = 0.0;                 ///< R, per coil [Ω]
  double bias_current_a = 0.0;                 ///< I0 [A]
  double derating = 1.0;                       ///< γ of eq. 17, multiplies the force [-], (0, 1]

  /// Throws std::invalid_argument naming the first parameter that is not finite and positive
  /// (and γ outside (0, 1]).
  void validate() const;
};

/// Linearized constants derived from the magnetics (paper 003, Table 1 with its OCR garbling
/// repaired; derivation in docs/limits.md):
///   L   = μ0 N² A_g / (2 G0)          coil inductance at the nominal gap [H]
///   k_I = 2 L I0 / (m G0)             current force constant per unit mass [m/(A·s²)]
///   k_x = k_I I0 / G0 = 2 L I0²/(m G0²)  position force constant per unit mass [1/s²]
/// The derating γ (eq. 17) is not folded in here: it scales k_I and k_x in the force equation.
struct LevitationBearingConstants {
  double inductance_h = 0.0;
  double current_gain = 0.0;   ///< k_I [m/(A·s²)] (Table 2's k_f, there in mm/(A·s²))
  double position_gain = 0.0;  ///< k_x [1/s²]
  double back_emf_gain = 0.0;  ///< I0/G0 [A/m], the ẋ coefficient of eq. 3
};

LevitationBearingConstants derive_constants(const LevitationBearingParameters& p);

/// The linearized bearing, eqs. 2, 3 and 17, with state [x, ẋ, I_c], input V_c [V] and outputs
/// [x (m), I_c (A)]:
///   ẍ   = γ (k_x x + k_I I_c)
///   İ_c = -(R/L) I_c - (I0/G0) ẋ + V_c / L
/// The characteristic polynomial is s³ + (R/L) s² - (R/L)·γ·k_x: the γ·k_I·(I0/G0)·s term of the
/// back-EMF cancels -γ·k_x·s exactly because k_x = k_I·I0/G0.
lti::StateSpace linearized_bearing(const LevitationBearingParameters& p);

/// Position-measurement (PM) plant, eq. 4: V_c → x, x(s)/V_c(s) = (γ k_I/L) / (s³ + (R/L)s² -
/// (R/L)γk_x). (The paper prints k_x/L in the numerator; the model gives γ·k_I/L, see
/// docs/limits.md.)
lti::StateSpace position_sensed_plant(const LevitationBearingParameters& p);

/// Current-measurement (CM, self-sensing) plant, eq. 5: V_c → I_c,
/// I_c(s)/V_c(s) = (1/L)(s² - γ k_x) / (s³ + (R/L)s² - (R/L)γk_x).
lti::StateSpace self_sensing_plant(const LevitationBearingParameters& p);

/// The open-loop unstable pole p0 and the self-sensing plant's non-minimum-phase zero z0, both
/// taken from the model (eigenvalues of A, transmission zeros of the CM plant), in rad/s.
struct UnstablePoleAndZero {
  double p0_rad_s = 0.0;  ///< the one real pole with Re > 0
  double z0_rad_s = 0.0;  ///< = √(γ k_x)
};
UnstablePoleAndZero unstable_pole_and_zero(const LevitationBearingParameters& p);

}  // namespace ambra::models
