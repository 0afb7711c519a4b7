#pragma once

#include <string>
#include <vector>

#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/nyquist.hpp"
#include "ambra/analysis/root.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

struct MachineStabilityOptions {
  models::LoopBreakPoint break_point = models::LoopBreakPoint::kBearingInput;
  NyquistOptions nyquist;  ///< real_system is set: the machine's loop is conjugate symmetric

  /// Throws std::invalid_argument naming the field: nyquist.validate().
  void validate() const;
};

/// Nominal stability of a machine at one speed, by two independent routes that must agree:
/// the eigenvalues of the closed-loop state space (models::closed_loop_state_space) and the
/// generalized Nyquist criterion on the block-evaluated loop L0(s) (paper 000 section 3:
/// stable iff det(I + L0) encircles the origin N_P times anticlockwise, N_P the open-loop
/// right-half-plane poles).
struct MachineStability {
  std::string machine;
  double speed_rad_s = 0.0;
  double speed_rpm = 0.0;
  std::string break_point;                   ///< "bearing_input" or "sensor_output"
  std::vector<ModalPole> closed_loop_poles;  ///< Im λ ≥ 0, sorted by natural frequency
  std::vector<Root> open_loop_poles;         ///< of L0 (plant and controller), Im λ ≥ 0
  int open_loop_rhp_poles = 0;               ///< counting both members of complex pairs
  /// From the eigenvalues, both members of pairs; poles within lti::imaginary_axis_band() of
  /// the axis included.
  int closed_loop_rhp_poles = 0;
  lti::StabilityVerdict closed_loop_stability = lti::StabilityVerdict::kUnstable;
  bool closed_loop_stable = false;  ///< closed_loop_stability is kStable
  NyquistResult nyquist;
  bool nyquist_consistent = false;  ///< Nyquist resolved and its Z equals the eigenvalue count
  ModalPole least_damped;           ///< the oscillatory rotor pole of smallest damping
};

MachineStability analyze_machine_stability(const models::AmbMachine& machine, double speed_rad_s,
                                           const MachineStabilityOptions& options = {});

const char* break_point_name(models::LoopBreakPoint at);

}  // namespace ambra::analysis
