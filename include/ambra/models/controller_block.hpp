#pragma once

#include <string>
#include <variant>
#include <vector>

#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"

namespace ambra::models {

/// PID with a first-order filtered derivative, as in paper 000 eq. A4:
///   C(s) = k_p (1 + 1/(T_i s)) + k_d s / (T_f s + 1).
/// The integral term is absent when T_i = ∞ (integral_time_s = 0 means "no integral" too);
/// the derivative term is absent when k_d = 0. Units: k_p [output/input], T_i [s], k_d
/// [output·s/input], T_f [s] (> 0 when k_d ≠ 0, so that C is proper).
struct PidBlock {
  double proportional_gain = 0.0;
  double integral_time_s = 0.0;           ///< T_i; 0 = no integral action
  double derivative_gain = 0.0;           ///< k_d
  double derivative_filter_time_s = 0.0;  ///< T_f
};

/// Second-order low-pass with unit DC gain: ω²/(s² + 2ζωs + ω²) (paper 000 eq. A4 with
/// ω = 3500 rad/s, 2ζω = 1050 1/s).
struct LowPass2Block {
  double natural_frequency_rad_s = 0.0;
  double damping_ratio = 0.0;
};

/// Lead-lag k (s/ω_z + 1)/(s/ω_p + 1), ω_z and ω_p > 0 [rad/s].
struct LeadLagBlock {
  double gain = 1.0;
  double zero_frequency_rad_s = 0.0;
  double pole_frequency_rad_s = 0.0;
};

/// Notch (s² + 2ζ_z ω s + ω²)/(s² + 2ζ_p ω s + ω²), unit gain far from ω; ζ_z < ζ_p gives a dip
/// of depth ζ_z/ζ_p at ω.
struct NotchBlock {
  double frequency_rad_s = 0.0;
  double zero_damping = 0.0;
  double pole_damping = 0.0;
};

/// A complex pole–zero pair with unit DC gain,
///   (ω_p²/ω_z²) (s² + 2ζ_z ω_z s + ω_z²)/(s² + 2ζ_p ω_p s + ω_p²),
/// the phase shaper paper 000 proposes for the bending mode ("introduce a complex pole zero pair
/// into the controller"): with ω_p < ω_z it lowers the phase between the two frequencies (and
/// the high-frequency gain by ω_p²/ω_z²), with ω_p > ω_z it raises it. ω [rad/s] > 0, ζ ≥ 0
/// (ζ_p > 0, so the block is stable).
struct PoleZeroPairBlock {
  double zero_frequency_rad_s = 0.0;
  double zero_damping = 0.0;
  double pole_frequency_rad_s = 0.0;
  double pole_damping = 0.0;
};
/// Any proper SISO transfer function num(s)/den(s).
struct TransferFunctionBlock {
  lti::RationalFunction function;
};

/// Any SISO state-space block (A, B, C, D).
struct StateSpaceBlock {
  lti::StateSpace system = lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1));
};

/// One SISO element of a controller channel.
using ControllerBlockKind = std::variant<PidBlock, LowPass2Block, LeadLagBlock, NotchBlock,
                                         PoleZeroPairBlock, TransferFunctionBlock, StateSpaceBlock>;

/// A block applied to the listed sensor channels (all channels when `channels` is empty), in
/// series with the blocks before it.
struct ControllerBlock {
  ControllerBlockKind kind;
  std::vector<int> channels;  ///< 0-based channel indices; empty = every channel
  bool applies_to(int channel) const;
};

/// The block's transfer function as a ratio of polynomials in s.
lti::RationalFunction block_transfer_function(const ControllerBlockKind& block);

/// A minimal SISO state-space realization of the block (input and output named "u", "y").
lti::StateSpace block_state_space(const ControllerBlockKind& block);

}  // namespace ambra::models
