#pragma once

#include <complex>
#include <vector>

#include "ambra/models/amb_machine.hpp"
#include "ambra/models/finite_element_rotor.hpp"

namespace ambra::analysis {

/// Where the truncation of a finite-element rotor to its first modes is checked.
struct RotorTruncationOptions {
  /// Spin speeds [rad/s]; empty: standstill and the machine's top speed.
  std::vector<double> speeds_rad_s;
  int frequency_points = 200;  ///< log-spaced, 1 Hz to the band's top

  /// Throws std::invalid_argument naming the field: speeds finite in [0, 1e7 1/min],
  /// frequency_points in [10, 10⁵].
  void validate() const;
};

struct RotorTruncationAtSpeed {
  double speed_rad_s = 0.0;
  double speed_rpm = 0.0;
  /// max over the reduced machine's closed-loop poles λ_r with |λ_r| ≤ 2π·band of
  /// min_f |λ_r − λ_f|/|λ_f|, λ_f the full model's closed-loop poles [-]; and that λ_r.
  double pole_error = 0.0;
  std::complex<double> worst_pole;
  /// max over the frequency grid of ‖P_full(jω) − P_reduced(jω)‖₂ / ‖P_full(jω)‖₂, P the
  /// plant from current references to sensor signals [-]; and where [Hz].
  double response_error = 0.0;
  double response_error_frequency_hz = 0.0;
};

/// The truncation error of the machine's modal rotor: the machine with the reduced rotor
/// against the same machine with every free-free mode kept, which is the full finite-element
/// model in modal coordinates (a change of basis, exact). The full model's modes beyond those
/// kept get the smallest of the kept damping ratios (0 without any).
struct RotorTruncation {
  int kept_modes = 0;
  int full_modes = 0;
  double band_hz = 0.0;  ///< the comparisons' band: the highest kept mode's natural frequency
  std::vector<RotorTruncationAtSpeed> speeds;
};

RotorTruncation check_rotor_truncation(const models::AmbMachine& reduced,
                                       const models::FiniteElementRotor& rotor,
                                       const models::FreeFreeModes& modes,
                                       const models::ModalReductionOptions& reduction,
                                       const RotorTruncationOptions& options);

}  // namespace ambra::analysis
