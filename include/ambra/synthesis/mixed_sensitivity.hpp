#pragma once

#include <optional>

#include "ambra/lti/state_space.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"

namespace ambra::synthesis {

/// Weights of the mixed-sensitivity problem
///   min_K ‖ [W1 S; W2 K S; W3 T] ‖∞,   S = (I + G K)⁻¹, T = G K S,
/// for a plant G with n_y outputs and n_u inputs in negative feedback u = K e, e = r - G u.
/// W1 and W3 are n_a × n_y (any n_a ≥ 1), W2 is n_b × n_u; an absent weight drops its rows.
/// At least one weight must act on the controls (W2 with full column rank D, or W3 with a
/// D-term through a G that has one), or the problem is singular (D12 rank deficient).
struct MixedSensitivityWeights {
  std::optional<lti::StateSpace> sensitivity;          ///< W1
  std::optional<lti::StateSpace> control_sensitivity;  ///< W2
  std::optional<lti::StateSpace> complementary;        ///< W3
};

/// The generalized plant of the mixed-sensitivity problem, inputs [r; u], outputs
/// [W1 e; W2 u; W3 G u; e], states [x_G; x_W1; x_W2; x_W3] (Skogestad–Postlethwaite §3.8).
/// Throws std::invalid_argument when a weight does not fit G or no weight is given.
GeneralizedPlant mixed_sensitivity_plant(const lti::StateSpace& plant,
                                         const MixedSensitivityWeights& weights);

/// Peaks of the loop's closed-loop maps for u = K e, each by the Hamiltonian method
/// (lti::hinf_norm); +∞ when the loop is not internally stable.
struct LoopNorms {
  bool stable = false;
  double sensitivity = 0.0;             ///< ‖S‖∞
  double complementary = 0.0;           ///< ‖T‖∞
  double control_sensitivity = 0.0;     ///< ‖K S‖∞
  double sensitivity_peak_rad_s = 0.0;  ///< where ‖S‖∞ is attained
  double complementary_peak_rad_s = 0.0;
};

/// S, T and K S of the negative-feedback loop of G and K, checked for internal stability on the
/// realization [x_G; x_K] (which is internal stability when both realizations are minimal).
LoopNorms loop_norms(const lti::StateSpace& plant, const lti::StateSpace& controller);

/// The closed loops themselves: S = (I + G K)⁻¹ and T = G K (I + G K)⁻¹ (n_y × n_y).
lti::StateSpace sensitivity_of(const lti::StateSpace& plant, const lti::StateSpace& controller);
lti::StateSpace complementary_of(const lti::StateSpace& plant, const lti::StateSpace& controller);

}  // namespace ambra::synthesis
