#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/rotor_truncation.hpp"
#include "ambra/models/amb_machine.hpp"
#include "ambra/models/finite_element_rotor.hpp"
#include "ambra/models/rotor_geometry.hpp"

namespace ambra::analysis {

/// A kept mode whose shape changes sign between a sensor plane and the bearing nearest to it:
/// the sensor sees the mode in antiphase with the force the bearing applies to it, so a
/// controller that damps it at one plane drives it at the other (the classic AMB instability
/// of non-collocation).
struct NonCollocatedMode {
  int mode = 0;  ///< 0-based, in the modal rotor
  std::string mode_name;
  int sensor = 0;
  int bearing = 0;
  double sensor_deflection = 0.0;   ///< the mass-normalized shape there [1/√kg]
  double bearing_deflection = 0.0;  ///< [1/√kg]
  double frequency_hz = 0.0;        ///< free-free
};

/// A free-free mode's deflection along the rotor, for its plot.
struct RotorModeShape {
  std::string name;           ///< "translation", "tilt", "bending 1", …
  double frequency_hz = 0.0;  ///< free-free natural frequency
  bool kept = false;          ///< in the machine's modal rotor
  /// w at every node, scaled to a largest |w| of 1 with that entry positive [-].
  std::vector<double> deflection;
};

struct RotorAnalysisOptions {
  int listed_modes = 10;  ///< free-free bending frequencies listed, in [1, 1000]
  RotorTruncationOptions truncation;
  /// The poles of the full finite-element rotor on its passive supports at this spin speed
  /// [rad/s] (SupportedRotorEigenproblem), up to supported_max_frequency_hz.
  std::optional<double> supported_speed_rad_s;
  /// Its Campbell diagram (sweep_supported_rotor_campbell); max_speed_rad_s 0: the machine's.
  std::optional<CampbellOptions> supported_campbell;
  double supported_max_frequency_hz = 5000.0;  ///< for supported_speed_rad_s, > 0

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// What `ambra rotor` reports of a rotor given by its geometry: the rigid rotor's mass
/// properties, the mesh, the free-free bending frequencies, the kept modes that a sensor sees in
/// antiphase with its bearing, and the truncation error of the machine's modal rotor.
struct RotorAnalysis {
  models::RotorMassProperties mass;
  int elements = 0;
  std::vector<double> node_positions_m;
  std::vector<double> bending_frequencies_hz;  ///< the first listed_modes free-free ones
  int kept_bending_modes = 0;
  /// The kept modes and the first bending mode beyond them (when the mesh has one).
  std::vector<RotorModeShape> mode_shapes;
  std::vector<NonCollocatedMode> non_collocated;
  RotorTruncation truncation;
  /// RotorAnalysisOptions::supported_speed_rad_s's poles, as a one-point sweep.
  std::optional<CampbellResult> supported_poles;
  std::optional<CampbellResult> supported_campbell;
  int dense_supported_points =
      0;  ///< speeds that needed the dense method (see SupportedRotorMethod)
};

/// Throws std::invalid_argument when a supported-rotor analysis is asked of a rotor without
/// supports. `rotor` and `modes` are the finite-element model of `geometry` and its free-free
/// modes, from which `machine`'s modal rotor was reduced with `reduction`.
RotorAnalysis analyze_rotor(const models::AmbMachine& machine,
                            const models::RotorGeometry& geometry,
                            const models::FiniteElementRotor& rotor,
                            const models::FreeFreeModes& modes,
                            const models::ModalReductionOptions& reduction,
                            const RotorAnalysisOptions& options);

}  // namespace ambra::analysis
