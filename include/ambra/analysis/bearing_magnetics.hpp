#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ambra/models/amb_machine.hpp"
#include "ambra/models/magnetic_bearing.hpp"

namespace ambra::analysis {

/// Options of analyze_bearing_magnetics(): the grid of paper 000's Figure 1, over which the
/// nonlinear circuit's k_C, k_p and L_dyn spread (docs/large-signal.md).
struct BearingMagneticsOptions {
  /// Airgaps swept, as factors of the nominal gap g0 [-], strictly increasing: Figure 1's 0.45,
  /// 0.5 and 0.55 mm for the compressor's g0 = 0.5 mm.
  std::vector<double> gap_factors{0.9, 1.0, 1.1};
  /// Largest static load, as a fraction of the load capacity at the nominal gap [-], in (0, 1]:
  /// 0.8 takes the compressor to where k_C has fallen to about half its centred value, the
  /// end of Figure 1's range.
  double max_load_fraction = 0.8;
  /// Static loads from 0 to max_load_fraction × capacity, evenly spaced with both ends [-].
  int load_steps = 9;

  /// Bounds that keep the sweep to at most 10⁵ operating points per bearing: about 3 s per bearing
  /// in a debug build, so that no input makes the analysis run for minutes.
  static constexpr std::size_t kMaxGapFactors = 100;
  static constexpr int kMaxLoadSteps = 1000;

  /// Throws std::invalid_argument naming the field and its value ("magnetics.load_steps = 1:
  /// ..."): gap_factors empty or longer than kMaxGapFactors, an entry not finite and > 0 or not
  /// above the one before; max_load_fraction not in (0, 1]; load_steps not in [2, kMaxLoadSteps].
  void validate() const;
};

/// One bearing's magnetic circuit, centred and over the sweep. x and y axes are alike.
struct BearingMagnetics {
  int index = 0;     ///< position in AmbMachine::bearings, 0-based
  std::string name;  ///< the bearing's name, or index + 1 when it has none
  /// The bearing as in the machine: its linear k_C, k_p, L_dyn and its circuit (magnetics set).
  models::RadialBearing bearing;
  models::AxisState centred;     ///< i_c = 0, x = 0 at the nominal gap
  double load_capacity_n = 0.0;  ///< f at i1 = i_max, i2 = 0, centred, nominal gap [N]
  std::vector<double> gaps_m;    ///< gap_factors × g0 [m]
  std::vector<double> loads_n;   ///< 0 .. max_load_fraction × load_capacity_n, load_steps [N]
  /// Rotor centred, i_c solved so that f = load: gap-major, gaps_m.size() × loads_n.size().
  std::vector<models::SpreadPoint> sweep;
  /// Over the points within the current limit; k_C,nom = (min + max)/2 (paper 000 section 2).
  models::ParameterSpread spread;
  double current_stiffness_factor_lower = 0.0;  ///< k_C,min / k_C,nom [-]
  double current_stiffness_factor_upper = 0.0;  ///< k_C,max / k_C,nom [-]
  /// Whether the machine's [uncertainty] bearing_gain interval contains [lower, upper].
  bool covered_by_uncertainty = false;
};

/// The magnetic circuits of a machine's bearings.
struct BearingMagneticsResult {
  std::string machine_name;
  double uncertainty_gain_lower = 0.0;  ///< the machine's bearing_gain interval [-]
  double uncertainty_gain_upper = 0.0;
  BearingMagneticsOptions options;
  std::vector<BearingMagnetics> bearings;  ///< those with a magnetic circuit, in machine order
};

/// Each bearing with a magnetic circuit (docs/large-signal.md): its centred linearization
/// (models::evaluate_axis at i_c = 0, x = 0), load capacity (models::load_capacity), paper 000's
/// Figure 1 sweep over airgap and static load (models::sweep_gap_and_load) and the spread of k_C
/// as factors of its nominal value beside the machine's bearing_gain uncertainty. Throws
/// std::invalid_argument for invalid options (options.validate()) or when no bearing has a
/// magnetic circuit.
BearingMagneticsResult analyze_bearing_magnetics(const models::AmbMachine& machine,
                                                 const BearingMagneticsOptions& options = {});

}  // namespace ambra::analysis
