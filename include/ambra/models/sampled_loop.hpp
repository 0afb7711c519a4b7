#pragma once

#include "ambra/lti/state_space.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::models {

/// How a continuous controller design becomes the difference equations a DSP runs.
enum class ControllerDiscretization {
  kTustin,  ///< bilinear, optionally prewarped (lti::discretize_bilinear)
  kZoh,     ///< the ZOH equivalent of the controller itself (lti::discretize_zoh)
};

/// A digital controller as it runs (issue 21): sampled every sample_period_s, its output
/// applied through a zero-order hold after delay_s (computation and PWM; any value, not only
/// whole samples). SI units.
struct SampledControl {
  double sample_period_s = 1e-4;
  double delay_s = 0.0;
  ControllerDiscretization discretization = ControllerDiscretization::kTustin;
  /// Tustin's prewarping frequency [rad/s] (the response is exact there); 0: none.
  double prewarp_rad_s = 0.0;

  /// Throws std::invalid_argument naming the field: a period that is not finite and in
  /// [1e-9, 1] s, a delay outside [0, 100 periods], a prewarping frequency outside
  /// [0, π/T) (it must lie below the Nyquist frequency).
  void validate() const;
};

/// The plant P = K_S G_R G_B at speed Ω (plant_state_space) as the controller sees it: its
/// current references through the zero-order hold and the delay, its sensor signals sampled at
/// t_k = kT (lti::discretize_zoh, exact). Discrete-time: 4n + 2n_b + ℓ·2n_b states for a
/// delay of ℓ − m periods.
lti::StateSpace sampled_plant_state_space(const AmbMachine& machine, double speed_rad_s,
                                          const SampledControl& control);

/// The controller (controller_state_space) discretized as `control` says. Discrete-time.
lti::StateSpace sampled_controller_state_space(const AmbMachine& machine,
                                               const SampledControl& control);

/// The sampled-data closed loop with negative feedback (as closed_loop_state_space), with the
/// real gain matrix K between the controller and the bearings (identity: the nominal loop).
/// Discrete-time: its A matrix's eigenvalues are the closed-loop poles z, stable iff every
/// |z| < 1; the equivalent s-plane pole of z is ln(z)/T.
lti::StateSpace sampled_closed_loop_state_space(const AmbMachine& machine, double speed_rad_s,
                                                const SampledControl& control,
                                                const Eigen::MatrixXd& bearing_gain);

}  // namespace ambra::models
