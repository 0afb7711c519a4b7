#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::synthesis {

/// What a redesign of a paper-000 machine must achieve, judged by the generalized Nyquist
/// diagram at every speed of `speeds_rpm` (paper 000, section 5 and its conclusions).
struct ModalTuningTargets {
  std::vector<double> speeds_rpm = {0.0, 50000.0};
  /// The uncertainty the certificate must cover: the paper's current-stiffness factors
  /// [0.5, 1.5] with a ±5° phase error and sensors ±10 % (no x–y coupling: ambra's gain sets
  /// carry a phase error only on diagonal K_B).
  models::GainUncertainty uncertainty{
      {0.5, 1.5, 0.9, 1.1}, 5.0 * 3.14159265358979323846 / 180.0, 0.0, 800.0, 1100.0, 0.5};
  /// The regions at loop scale 1 must stay this far outside the performance circle (r from
  /// the uncertainty): penetration ≤ -clearance.
  double performance_clearance = 0.0;
  /// The band around the bending mode where the phase tolerance is measured [Hz]
  /// (D-scaled regions, unit-gain K_B rotated by ±ψ).
  double bending_band_min_hz = 700.0;
  double bending_band_max_hz = 1200.0;
  /// Sensor noise and amplifier headroom: the controller's largest gain
  /// max σ̄(G_C(j2πf)) [A/m] over [controller_band_min_hz, controller_band_max_hz] (above the
  /// rigid-body crossover, where the integral action no longer counts) may exceed the
  /// original's by at most this factor (default: no limit, the targets alone; the peak
  /// is always reported). The search buys robustness with controller gain: the compressor's
  /// redesign meets every other target at 8.7 × the original's peak, not at 2 × or 6 ×
  /// (docs/synthesis.md).
  double controller_gain_ratio = std::numeric_limits<double>::infinity();
  double controller_band_min_hz = 100.0;
  double controller_band_max_hz = 5000.0;
};

/// Options of tune_modal_controller().
struct ModalTuningOptions {
  ModalTuningTargets targets;
  int max_evaluations = 6000;  ///< objective evaluations of the derivative-free search in all
  int restarts = 3;            ///< new searches from the best point when one has converged
  /// Progress callback (evaluation count, best score so far); may be empty.
  std::function<void(int, double)> progress;

  /// Throws std::invalid_argument naming the field: max_evaluations in [1, 10⁷], restarts in
  /// [0, 1000], at least one target speed, every one finite and ≥ 0; the bands 0 < min < max,
  /// finite; performance_clearance finite; controller_gain_ratio > 1 (∞: no limit).
  void validate() const;
};

/// The margins of one controller at one speed, as the tuning scores them.
struct ModalMargins {
  double speed_rpm = 0.0;
  bool nominal_stable = false;
  double gain_lower = 1.0;         ///< certified current-stiffness interval, lower end
  double gain_upper = 1.0;         ///< upper end
  double penetration = 0.0;        ///< into the performance circle at loop scale 1
  double bending_phase_deg = 0.0;  ///< certified ±ψ in the bending band
  /// max σ̄(G_C(j2πf)) over the controller band [A/m] (independent of speed).
  double controller_peak_a_per_m = 0.0;
  double controller_peak_hz = 0.0;  ///< where it is reached
};

/// The filter of one modal channel: PID k_p (1 + 1/(T_i s) + T_d s/(T_f s + 1)), a second-order
/// low-pass ω²/(s² + 2ζωs + ω²) and a complex pole–zero pair with unit DC gain
/// (models::PoleZeroPairBlock). Each channel has its own, so that the tilt channel can have
/// less gain at its phase crossover than the translation channel (paper 000, conclusions).
struct ModalChannelParameters {
  double kp = 0.0, ti_s = 0.0, td_s = 0.0;
  double lowpass_rad_s = 0.0, lowpass_zeta = 0.0;
  double pair_zero_rad_s = 0.0, pair_zero_zeta = 0.0, pair_pole_rad_s = 0.0, pair_pole_zeta = 0.0;
};

/// The parameters the tuning varies: one filter per modal channel (translation, tilt) and the
/// derivative filter time T_f [s] they share.
struct ModalControllerParameters {
  ModalChannelParameters translation, tilt;
  double derivative_filter_s = 0.0;
};

/// The machine with its controller replaced by the modal structure and these blocks.
models::AmbMachine with_modal_controller(const models::AmbMachine& machine,
                                         const ModalControllerParameters& p);

/// The modal controller closest to a decentralized one (paper 000 A4): each modal channel gets
/// the PID of the original scaled by the rigid-body diagonal of B_b·coupling·C_S, the original's
/// low-pass, and a neutral pole–zero pair (zero = pole) at the bending mode's frequency.
/// Throws std::invalid_argument when the machine's controller is not a PID and a low-pass.
ModalControllerParameters modal_equivalent(const models::AmbMachine& machine);

/// The margins of `machine` at every target speed.
std::vector<ModalMargins> modal_margins(const models::AmbMachine& machine,
                                        const ModalTuningTargets& targets);

/// Result of tune_modal_controller().
struct ModalTuningResult {
  ModalControllerParameters start, tuned;
  models::AmbMachine original, redesign;  ///< redesign = original with the tuned controller
  std::vector<ModalMargins> original_margins, start_margins, redesign_margins;
  double start_score = 0.0, score = 0.0;  ///< min over the normalized slacks (> 0: all met)
  int evaluations = 0;
  bool targets_met = false;  ///< every slack of the redesign ≥ 0
};

/// Tunes the modal controller of paper 000's proposed structure against the generalized
/// Nyquist diagram's certified margins: maximizes the smallest of the normalized slacks
///   log(0.5/lower)/0.1, log(upper/1.5)/0.1, (-penetration - clearance)/0.05,
///   (ψ_bending - ψ_bending,original)/10°, log(ratio·peak_original/peak)/0.1
/// over all target speeds (a maximin by the subplex method, NLopt LN_SBPLX, in log-parameters
/// from modal_equivalent()). Every number in the result is recomputed on the final controller.
ModalTuningResult tune_modal_controller(const models::AmbMachine& machine,
                                        const ModalTuningOptions& options = {});

}  // namespace ambra::synthesis
