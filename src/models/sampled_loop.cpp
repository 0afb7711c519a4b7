#include "ambra/models/sampled_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ambra/lti/discretization.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/check.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::models {

void SampledControl::validate() const {
  numerics::require_in_closed(sample_period_s, 1e-9, 1.0, "controller.sample_period_s");
  numerics::require_in_closed(delay_s, 0.0, 100.0 * sample_period_s, "controller.delay_s");
  numerics::require_in_closed(prewarp_rad_s, 0.0, numerics::kPi / sample_period_s,
                              "controller.prewarp_rad_s");
  if (prewarp_rad_s * sample_period_s >= numerics::kPi) {
    throw std::invalid_argument("controller.prewarp_rad_s = " + std::to_string(prewarp_rad_s) +
                                ": must lie below the Nyquist frequency pi/T");
  }
}

lti::StateSpace sampled_plant_state_space(const AmbMachine& machine, double speed_rad_s,
                                          const SampledControl& control) {
  control.validate();
  return lti::discretize_zoh(plant_state_space(machine, speed_rad_s), control.sample_period_s,
                             control.delay_s);
}

lti::StateSpace sampled_controller_state_space(const AmbMachine& machine,
                                               const SampledControl& control) {
  control.validate();
  const lti::StateSpace k = controller_state_space(machine);
  if (control.discretization == ControllerDiscretization::kZoh) {
    return lti::discretize_zoh(k, control.sample_period_s);
  }
  // Prewarped Tustin, s = (ω_p / tan(ω_p T/2)) (z − 1)/(z + 1), is the plain bilinear map with
  // T/2 replaced by tan(ω_p T/2)/ω_p (Franklin, Powell, Workman 1998, section 6.3.1).
  const double t = control.sample_period_s;
  const double effective =
      control.prewarp_rad_s > 0.0
          ? 2.0 * std::tan(0.5 * control.prewarp_rad_s * t) / control.prewarp_rad_s
          : t;
  return lti::discretize_bilinear(k, effective);
}

lti::StateSpace sampled_closed_loop_state_space(const AmbMachine& machine, double speed_rad_s,
                                                const SampledControl& control,
                                                const Eigen::MatrixXd& bearing_gain) {
  AMBRA_DEMAND(bearing_gain.rows() == machine.num_inputs() &&
               bearing_gain.cols() == machine.num_inputs());
  const lti::StateSpace plant = sampled_plant_state_space(machine, speed_rad_s, control);
  // The gain acts on the currents the bearings receive, a static map that commutes with the
  // hold and the delay: it may stand before the discretized plant.
  const lti::StateSpace gained = lti::series(
      lti::StateSpace::Gain(bearing_gain, plant.input_names(), plant.input_names()), plant);
  return lti::feedback(gained, sampled_controller_state_space(machine, control),
                       lti::FeedbackSign::kNegative);
}

}  // namespace ambra::models
