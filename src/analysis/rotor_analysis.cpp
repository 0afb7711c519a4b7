#include "ambra/analysis/rotor_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ambra/analysis/supported_rotor.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {

void RotorAnalysisOptions::validate() const {
  numerics::require_count(listed_modes, 1, 1000, "rotor.listed_modes");
  truncation.validate();
  if (supported_speed_rad_s) {
    numerics::require_in_closed(*supported_speed_rad_s, 0.0, models::rpm_to_rad_s(1e7),
                                "rotor.supported_speed");
  }
  if (supported_campbell) supported_campbell->validate();
  numerics::require_in_closed(supported_max_frequency_hz, 1e-3, 1e7,
                              "rotor.supported_max_frequency_hz");
}

RotorAnalysis analyze_rotor(const models::AmbMachine& machine,
                            const models::RotorGeometry& geometry,
                            const models::FiniteElementRotor& fe,
                            const models::FreeFreeModes& modes,
                            const models::ModalReductionOptions& reduction,
                            const RotorAnalysisOptions& options) {
  options.validate();
  RotorAnalysis r;
  r.mass = models::rotor_mass_properties(fe);
  r.elements = fe.num_nodes() - 1;
  r.node_positions_m.assign(fe.node_positions_m.begin(), fe.node_positions_m.end());
  const Eigen::Index bending = modes.frequencies_rad_s.size() - 2;
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(bending, options.listed_modes); ++k) {
    r.bending_frequencies_hz.push_back(modes.frequencies_rad_s(2 + k) / numerics::kTwoPi);
  }
  const models::ModalRotor& rotor = machine.rotor;
  r.kept_bending_modes = rotor.num_modes() - 2;
  const Eigen::Index shown = std::min<Eigen::Index>(rotor.num_modes() + 1, modes.shapes.cols());
  for (Eigen::Index k = 0; k < shown; ++k) {
    RotorModeShape shape;
    shape.name = k < rotor.num_modes() ? rotor.mode_name(static_cast<int>(k))
                                       : "bending " + std::to_string(k - 1);
    shape.frequency_hz = modes.frequencies_rad_s(k) / numerics::kTwoPi;
    shape.kept = k < rotor.num_modes();
    Eigen::VectorXd w(fe.num_nodes());
    for (int i = 0; i < fe.num_nodes(); ++i) w(i) = modes.shapes(2 * i, k);
    Eigen::Index largest = 0;
    w.cwiseAbs().maxCoeff(&largest);
    w /= w(largest);
    shape.deflection.assign(w.begin(), w.end());
    r.mode_shapes.push_back(std::move(shape));
  }
  for (int i = 0; i < rotor.num_sensors(); ++i) {
    int nearest = 0;
    for (int j = 1; j < rotor.num_bearings(); ++j) {
      if (std::abs(geometry.bearing_positions_m[j] - geometry.sensor_positions_m[i]) <
          std::abs(geometry.bearing_positions_m[nearest] - geometry.sensor_positions_m[i])) {
        nearest = j;
      }
    }
    for (int k = 2; k < rotor.num_modes(); ++k) {
      const double at_sensor = rotor.sensor_output(i, k),
                   at_bearing = rotor.bearing_input(k, nearest);
      if (at_sensor * at_bearing < 0.0) {
        r.non_collocated.push_back({k, rotor.mode_name(k), i, nearest, at_sensor, at_bearing,
                                    modes.frequencies_rad_s(k) / numerics::kTwoPi});
      }
    }
  }
  r.truncation = check_rotor_truncation(machine, fe, modes, reduction, options.truncation);

  if (options.supported_speed_rad_s || options.supported_campbell) {
    if (fe.supports.empty()) {
      throw std::invalid_argument(
          "the rotor has no [[rotor.supports]]: its poles on passive supports need at least one");
    }
    const SupportedRotorEigenproblem problem(fe, modes, reduction);
    const std::string& name = machine.name;
    if (options.supported_speed_rad_s) {
      double band = 0.0;
      SupportedRotorMethod method = SupportedRotorMethod::kShiftInvert;
      const std::vector<ModalPole> p = problem.poles(
          *options.supported_speed_rad_s, options.supported_max_frequency_hz, band, method);
      if (method == SupportedRotorMethod::kDense) ++r.dense_supported_points;
      CampbellResult& one = r.supported_poles.emplace();
      one.machine = name;
      append_campbell_point(one, *options.supported_speed_rad_s, p, band,
                            options.supported_max_frequency_hz);
    }
    if (options.supported_campbell) {
      CampbellOptions c = *options.supported_campbell;
      if (c.max_speed_rad_s == 0.0) c.max_speed_rad_s = machine.max_speed_rad_s;
      int dense = 0;
      r.supported_campbell = sweep_supported_rotor_campbell(problem, c, name, &dense);
      r.dense_supported_points += dense;
    }
  }
  return r;
}

}  // namespace ambra::analysis
