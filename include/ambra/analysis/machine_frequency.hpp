#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ambra/analysis/mimo_frequency.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// Frequency grid of a machine's loop analyses: log-spaced between the limits plus clusters
/// around every lightly damped open- and closed-loop pole (lti::pole_aware_grid), so that the
/// bending resonance (ζ ≈ 0.003) is resolved at every speed.
struct MachineFrequencyOptions {
  double min_frequency_hz = 1.0;
  double max_frequency_hz = 2000.0;
  int base_points = 400;
  models::LoopBreakPoint break_point = models::LoopBreakPoint::kBearingInput;

  /// Throws std::invalid_argument naming the field: 0 < min_frequency_hz < max_frequency_hz, both
  /// finite; base_points in [2, 10⁶].
  void validate() const;
};

/// The pole-aware grid (lti::pole_aware_grid) from the poles of the open loop at the break point
/// and of the closed loop, over [min_frequency_hz, max_frequency_hz]. closed_loop_poles, when
/// given, are used instead of computing them again (a caller that needs them anyway).
std::vector<double> machine_frequency_grid(
    const models::AmbMachine& machine, double speed_rad_s, const MachineFrequencyOptions& options,
    const std::vector<std::complex<double>>* closed_loop_poles = nullptr);

/// L0(jω_k) by the block path on a grid (empty matrix where ω_k is a pole).
std::vector<Eigen::MatrixXcd> evaluate_open_loop(const models::MachineLoop& loop,
                                                 std::span<const double> omega_rad_s,
                                                 models::LoopBreakPoint at);

/// A crossing of one characteristic locus: of the unit circle (gain crossover, with the phase
/// margin 180° + arg λ wrapped to (−180°, 180°]: > 0 a phase lag of that size, < 0 a phase
/// lead of |margin|, reaches −1) or of the negative real axis (phase crossover, with the gain
/// margin 1/|λ|: the factor on the loop gain that brings that locus to −1).
struct LocusCrossing {
  int branch = 0;
  double frequency_hz = 0.0;
  std::complex<double> value;
  double margin = 0.0;  ///< phase margin [deg] or gain margin [-]
};

/// Characteristic loci and the classical MIMO measures of L0 at one speed (`ambra loci`).
struct MachineLoci {
  std::string machine;
  double speed_rpm = 0.0;
  std::string break_point;
  MimoFrequencyAnalysis analysis;
  std::vector<LocusCrossing> gain_crossovers;   ///< |λ_b| = 1
  std::vector<LocusCrossing> phase_crossovers;  ///< λ_b on the negative real axis
  double min_phase_margin_deg = 0.0;            ///< smallest |phase margin| over the crossovers
  double min_gain_margin_upper = 0.0;           ///< smallest margin > 1 (gain increase)
  double max_gain_margin_lower = 0.0;           ///< largest margin < 1 (gain decrease)
  double max_henrici_near_crossover = 0.0;      ///< departure from normality at the crossovers
  double gershgorin_excludes_fraction = 0.0;    ///< of the grid where row bands exclude −1
  double mees_excludes_fraction = 0.0;          ///< … with Mees' optimal scaling (rows)
};

MachineLoci analyze_machine_loci(const models::AmbMachine& machine, double speed_rad_s,
                                 const MachineFrequencyOptions& options = {});

/// Per-channel peak of |S_ii| with the other loops closed, and its ISO 14839-3 zone.
struct ChannelSensitivityPeak {
  std::string channel;
  double peak = 0.0;
  double frequency_hz = 0.0;
  char zone = 'A';
};

/// S and T at the plant input (bearing currents) and output (sensors) (`ambra sensitivity`).
struct MachineSensitivity {
  std::string machine;
  double speed_rpm = 0.0;
  std::vector<double> frequency_hz;
  MimoFrequencyAnalysis input;                         ///< L0 broken at the bearing input
  MimoFrequencyAnalysis output;                        ///< L0 broken at the sensor output
  std::vector<ChannelSensitivityPeak> input_channels;  ///< the ISO 14839-3 channels
  std::vector<ChannelSensitivityPeak> output_channels;
  char worst_zone = 'A';  ///< over the input channels (injection at the controller output)
};

MachineSensitivity analyze_machine_sensitivity(const models::AmbMachine& machine,
                                               double speed_rad_s,
                                               const MachineFrequencyOptions& options = {});

}  // namespace ambra::analysis
