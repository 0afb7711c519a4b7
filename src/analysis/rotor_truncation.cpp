#include "ambra/analysis/rotor_truncation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {

void RotorTruncationOptions::validate() const {
  for (std::size_t i = 0; i < speeds_rad_s.size(); ++i) {
    numerics::require_in_closed(speeds_rad_s[i], 0.0, models::rpm_to_rad_s(1e7),
                                "truncation.speeds[" + std::to_string(i) + "]");
  }
  numerics::require_count(frequency_points, 10, 100'000, "truncation.frequency_points");
}

RotorTruncation check_rotor_truncation(const models::AmbMachine& reduced,
                                       const models::FiniteElementRotor& rotor,
                                       const models::FreeFreeModes& modes,
                                       const models::ModalReductionOptions& reduction,
                                       const RotorTruncationOptions& options) {
  options.validate();
  RotorTruncation result;
  result.kept_modes = reduced.rotor.num_modes();
  result.full_modes = static_cast<int>(modes.shapes.cols());

  models::AmbMachine full = reduced;
  full.rotor = models::reduce_to_modal_rotor(
      rotor, modes, models::keep_every_mode(reduction, result.full_modes - 2));

  const double top = modes.frequencies_rad_s(result.kept_modes - 1);
  result.band_hz = top / numerics::kTwoPi;
  const double band_rad_s = std::max(top, numerics::kTwoPi * 1.0);
  const std::vector<double> grid =
      lti::log_grid(numerics::kTwoPi * 1.0, std::max(band_rad_s, numerics::kTwoPi * 2.0),
                    options.frequency_points);

  std::vector<double> speeds = options.speeds_rad_s;
  if (speeds.empty()) speeds = {0.0, reduced.max_speed_rad_s};
  for (const double speed : speeds) {
    RotorTruncationAtSpeed at;
    at.speed_rad_s = speed;
    at.speed_rpm = models::rad_s_to_rpm(speed);
    const std::vector<std::complex<double>> poles_full =
        lti::poles(models::closed_loop_state_space(full, speed));
    const std::vector<std::complex<double>> poles_reduced =
        lti::poles(models::closed_loop_state_space(reduced, speed));
    for (const std::complex<double>& p : poles_reduced) {
      if (std::abs(p) > band_rad_s) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const std::complex<double>& q : poles_full) {
        nearest = std::min(nearest, std::abs(p - q) / std::max(std::abs(q), 1e-300));
      }
      if (nearest > at.pole_error) {
        at.pole_error = nearest;
        at.worst_pole = p;
      }
    }
    const models::MachineLoop loop_full(full, speed), loop_reduced(reduced, speed);
    const auto spectral_norm = [](const Eigen::MatrixXcd& x) {
      return Eigen::JacobiSVD<Eigen::MatrixXcd>(x).singularValues()(0);
    };
    // An isotropic machine's plant is unitarily similar to blockdiag(P₊, P₋) (the same U for
    // both models), so its norm and the norm of the difference are the larger of the halves':
    // two n×n solves per point instead of one 2n×2n.
    const bool halves = loop_full.is_isotropic() && loop_reduced.is_isotropic();
    for (const double w : grid) {
      lti::ResponseStatus status_full = lti::ResponseStatus::kOk;
      lti::ResponseStatus status_reduced = lti::ResponseStatus::kOk;
      double scale = 0.0, difference = 0.0;
      if (halves) {
        Eigen::MatrixXcd fp, fm, rp, rm, controller;
        loop_full.isotropic_plant_and_controller({0.0, w}, fp, fm, controller, &status_full);
        loop_reduced.isotropic_plant_and_controller({0.0, w}, rp, rm, controller, &status_reduced);
        if (status_full == lti::ResponseStatus::kOk && status_reduced == lti::ResponseStatus::kOk) {
          scale = std::max(spectral_norm(fp), spectral_norm(fm));
          difference = std::max(spectral_norm(fp - rp), spectral_norm(fm - rm));
        }
      } else {
        const Eigen::MatrixXcd pf = loop_full.plant({0.0, w}, &status_full);
        const Eigen::MatrixXcd pr = loop_reduced.plant({0.0, w}, &status_reduced);
        if (status_full == lti::ResponseStatus::kOk && status_reduced == lti::ResponseStatus::kOk) {
          scale = spectral_norm(pf);
          difference = spectral_norm(pf - pr);
        }
      }
      // On a pole of either plant (an undamped mode exactly on the grid) the point says nothing.
      if (!(scale > 0.0)) continue;
      const double error = difference / scale;
      if (error > at.response_error) {
        at.response_error = error;
        at.response_error_frequency_hz = w / numerics::kTwoPi;
      }
    }
    result.speeds.push_back(at);
  }
  return result;
}

}  // namespace ambra::analysis
