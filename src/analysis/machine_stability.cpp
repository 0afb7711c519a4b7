#include "ambra/analysis/machine_stability.hpp"

#include <algorithm>
#include <limits>

#include "ambra/lti/poles_zeros.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;

std::vector<Root> upper_half(const std::vector<cd>& values) {
  std::vector<cd> kept;
  for (const cd& v : values) {
    if (v.imag() >= 0.0) kept.push_back(v);
  }
  std::sort(kept.begin(), kept.end(), [](cd a, cd b) { return std::abs(a) < std::abs(b); });
  return make_roots(kept);
}

}  // namespace

const char* break_point_name(models::LoopBreakPoint at) {
  return at == models::LoopBreakPoint::kBearingInput ? "bearing_input" : "sensor_output";
}

void MachineStabilityOptions::validate() const { nyquist.validate(); }

MachineStability analyze_machine_stability(const models::AmbMachine& machine, double speed_rad_s,
                                           const MachineStabilityOptions& options) {
  options.validate();
  MachineStability r;
  r.machine = machine.name;
  r.speed_rad_s = speed_rad_s;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  r.break_point = break_point_name(options.break_point);

  const std::vector<cd> open =
      lti::poles(models::open_loop_state_space(machine, speed_rad_s, options.break_point));
  r.open_loop_poles = upper_half(open);
  // The controller's integrators are exact poles at 0 that rounding places at ±1e-17: the
  // imaginary axis is a band of the Nyquist criterion's own relative width.
  const double axis = options.nyquist.axis_pole_tolerance;
  r.open_loop_rhp_poles = static_cast<int>(std::count_if(open.begin(), open.end(), [axis](cd p) {
    return p.real() > axis * std::max(1.0, std::abs(p));
  }));
  const lti::StateSpace closed_loop = models::closed_loop_state_space(machine, speed_rad_s);
  const std::vector<cd> closed = lti::poles(closed_loop);
  // Poles within the band of the axis count as right-half-plane poles: the axis is not stable.
  const double band = lti::imaginary_axis_band(closed_loop.a());
  r.closed_loop_rhp_poles = static_cast<int>(
      std::count_if(closed.begin(), closed.end(), [band](cd p) { return p.real() >= -band; }));
  r.closed_loop_stability = lti::classify_poles(closed, band);
  r.closed_loop_stable = r.closed_loop_stability == lti::StabilityVerdict::kStable;
  r.closed_loop_poles = closed_loop_modal_poles(machine, speed_rad_s);
  double least = std::numeric_limits<double>::infinity();
  for (const ModalPole& p : r.closed_loop_poles) {
    if (p.mode >= 0 && p.whirl != Whirl::kNotOscillatory && p.root.damping &&
        *p.root.damping < least) {
      least = *p.root.damping;
      r.least_damped = p;
    }
  }

  const models::MachineLoop loop(machine, speed_rad_s);
  NyquistOptions nyquist = options.nyquist;
  nyquist.real_system = true;
  const models::LoopBreakPoint at = options.break_point;
  r.nyquist = evaluate_nyquist_criterion([&loop, at](cd s) { return loop.open_loop(s, at); }, open,
                                         nyquist);
  r.nyquist_consistent = r.nyquist.status == NyquistStatus::kOk &&
                         r.nyquist.closed_loop_rhp_poles == r.closed_loop_rhp_poles;
  return r;
}

}  // namespace ambra::analysis
